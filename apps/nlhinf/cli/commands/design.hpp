#pragma once
/// @file
/// `nlhinf design`: the gains of a scenario, their analytic bounds and the certificate λmax
/// (docs/gain-design.md; the CSV columns are in docs/csv-format.md).
///
/// - design = "given": the gains come from the scenario, in the units `controller.gains` names
///   ("normalized" = barred, Sec. VII.B; "physical"). Infeasible gains are still reported (it
///   is an analysis): the row says feasible = 0 and the command warns on stderr.
/// - design = "bounds": each gain = margin × its analytic bound (nlhinf::scaled_bounds), evaluated
///   in the problem of `controller.gains` (the normalized vehicle and trim, or the physical ones).
/// - Barred ↔ physical gains by Eq. (58) (Normalization); c_eta by Eq. (41) in each system.
/// - bound_c_* columns: the analytic bounds in the NORMALIZED problem, bound_c_omega_bar at the
///   design's C̄σ (and C̄ωε): +inf (`inf`) when C̄σ does not satisfy its own bound.
/// - lambda_max / lambda_max_bar: λmax of the mode's certificate (ModeProperties::certificate_name)
///   in the physical / normalized problem. J = Euclidean norm of the barred gains the mode uses;
///   feasible = 1 when λmax < 0 in the units of `controller.gains`.
/// - design = "min_energy" / "max_convergence" (Sec. VII.D.2-3): always in the NORMALIZED problem,
///   as the paper's J, β and I are normalized. An optimizing design that cannot meet its request
///   still delivers its best point: the row is written, then the command exits 4 with a message
///   naming the key, what was asked and the best value reachable.
/// - Columns a mode does not use are empty.

#include <optional>
#include <string>
#include <vector>

#include <nlhinf/control/modes.hpp>
#include <nlhinf/core/gains.hpp>
#include <nlhinf/core/weights.hpp>
#include <nlhinf/design/bandwidth_limit.hpp>
#include <nlhinf/design/implementation_limits.hpp>
#include <nlhinf/design/within_limits.hpp>

#include "cli/csv.hpp"
#include "cli/scenario.hpp"

namespace nlhinf::cli {

/// One row of the `design` CSV. Optional fields are empty where the mode does not use them.
struct DesignRow {
  ModeId mode = ModeId::of<VelocityBodyRateMode>();
  DesignMethod design = DesignMethod::given;
  GainUnits gains = GainUnits::normalized;
  nlhinf::DesignWeightsd weights;
  std::optional<double> c_sigma_bar, c_omega_bar, c_omega_eps_bar, c_eta_bar;  ///< normalized (barred)
  std::optional<double> c_sigma, c_omega, c_omega_eps, c_eta;                  ///< physical
  std::optional<double> bound_c_sigma_bar, bound_c_omega_bar, bound_c_omega_eps_bar;
  double lambda_max = 0;      ///< certificate λmax, physical problem
  double lambda_max_bar = 0;  ///< certificate λmax, normalized problem
  double J = 0;               ///< ‖barred gains used‖
  bool feasible = false;      ///< λmax < 0 in the units of `gains` (optimizing designs: normalized, target met)
  /// Non-empty when an optimizing design could not meet its request: the lines of the exit-4
  /// message (design_warning throws them after the row has been written).
  std::vector<std::string> infeasible;

  /// The design's loop (the one `nlhinf margins` analyses) and what the certificate costs at its
  /// γ and ρu, in the problem `feasible` refers to (docs/gain-design.md#the-price-of-the-certificate).
  /// Set by time_design: always for `nlhinf design`, in every command when the scenario sets a limit.
  std::optional<LoopTiming> timing;
  std::optional<CertifiedBandwidthLimit> limit;
  std::optional<double> limit_c_omega_bar, limit_c_omega;  ///< C*, normalized and physical (rate gain used)
  ImplementationLimits limits;                             ///< those of the scenario
  /// The limits the design misses, one message line each: exit 4 for a computed design (after
  /// the row is written), a warning for design = "given" (an analysis) and in `run`.
  std::vector<std::string> limit_failures;
  /// max_performance: the scale s of ρσ, ρω, ρη (the row's weights are the scaled ones).
  std::optional<double> weight_scale;

  /// λmax in the units of `gains` (the one `feasible` is decided on).
  [[nodiscard]] double lambda_max_design_units() const noexcept {
    return gains == GainUnits::normalized ? lambda_max_bar : lambda_max;
  }
};

/// The column names of the `design` CSV, in order (docs/csv-format.md).
[[nodiscard]] const std::vector<std::string>& design_columns();

/// The implementation limits of the scenario: controller.min_delay_margin, max_crossover, sample_rate.
[[nodiscard]] ImplementationLimits limits_of(const Scenario& scenario);

/// What the certificate costs the scenario's mode at its γ and ρu, in the units its design
/// certifies (normalized for the optimizing designs and for controller.gains = "normalized"),
/// on the scenario's plant. Modes without gains: a default (no floor) limit.
[[nodiscard]] CertifiedBandwidthLimit certificate_price(const Scenario& scenario);

/// The warning `check` and `design` print when controller.sample_rate cannot hold any certified
/// design (naming the rate it would need), or empty.
[[nodiscard]] std::string sample_rate_warning(const Scenario& scenario, const CertifiedBandwidthLimit& limit);

/// Fills the row's timing, limit and limit_failures (see DesignRow).
void time_design(const Scenario& scenario, DesignRow& row);

/// Designs (or analyses) the scenario's gains. Throws ScenarioError for open_loop or a
/// min_energy β ≥ 0 (exit 3), Error(design_infeasible) when no positive finite gain satisfies a
/// bound (exit 4), and Error(numerical_failure) when NLopt cannot run (exit 5). An optimizing
/// design that cannot meet its request returns its best point with `infeasible` set.
[[nodiscard]] DesignRow compute_design(const Scenario& scenario);

/// The header and the one row (no metadata lines).
[[nodiscard]] CsvTable design_table(const DesignRow& row);

/// The warning printed when the certificate is not negative definite or a given design misses a
/// limit (lines joined by "\nwarning: "), or empty. For a row with `infeasible` set, or a
/// computed design that misses a limit, it throws Error(design_infeasible) with those lines instead:
/// `nlhinf design` calls it after writing the row, which is how exit 4 still delivers the best
/// point (docs/cli.md: exit 4 = design infeasible).
[[nodiscard]] std::string design_warning(const DesignRow& row);

}  // namespace nlhinf::cli
