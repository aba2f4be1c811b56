#pragma once
/// @file
/// `nlhinf run`: closed-loop simulation of a scenario (docs/simulation.md) — the `run` CSV
/// (docs/csv-format.md) and the metrics of the summary.
///
/// - The mode's law runs with exactly the gains `nlhinf design` prints (compute_design), in
///   physical units; metrics that only mean something normalized (the L2 gain, ERRATA 14) are
///   computed in the normalized units of Sec. VII.B (sim::Metrics).
/// - Disturbance: gust.model = "none": d = 0; "dryden": Eq. (56) from the Dryden gust velocities
///   (V_t = |Σ0|, b = vehicle.span, σ_w = gust.intensity or Eq. 55 from gust.scale_length);
///   "gauss_markov": the six Gauss–Markov processes are the body-axis force and moment directly.
/// - With a gust and a controller, the open-loop twin (u = 0) is simulated under the SAME gust
///   realization (seed gust.seed, run 0) for l2_gain_open and rms_h1_open.
/// - Defaults: cli/settings.hpp (static) and choose_integrator in run_loop.hpp (from the loop).
/// Everything a run resolved is in RunResult as values; text is made from it only where output is
/// written (cli/commands/run_report.hpp).

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlhinf/control/sampled_controller.hpp>
#include <nlhinf/sim/metrics.hpp>
#include <nlhinf/sim/options.hpp>
#include <nlhinf/sim/sampled_loop.hpp>

#include "cli/commands/design.hpp"
#include "cli/scenario.hpp"

namespace nlhinf::cli {

/// Integrator counters of one integration.
struct RunStatistics {
  long steps = 0;
  long rhs_evaluations = 0;
  long jacobian_rhs_evaluations = 0;
  long segments = 0;
  long restarts = 0;
  double wall_seconds = 0;  ///< never written to the CSV
};

/// Why an integration runs with the integrator it has (choose_integrator, run_loop.hpp).
enum class IntegratorReason {
  given,           ///< simulation.method names it
  gust_default,    ///< with a gust, from the trim, the continuous law: exponential_rk4_gust
  away_from_trim,  ///< with a gust, started away from the trim: rk4_hold (the exponential methods linearize at it)
  sampled,         ///< with a gust and a sampled-data controller: rk4_hold (the exponential methods cannot)
  twin,            ///< the open-loop twin of a defaulted gust run: rk4_hold (not stiff, drifts from the trim)
  non_stiff,       ///< no gust, the loop's stiffness ρ·T at or below kStiffnessLimit: adams
  stiff,           ///< no gust, ρ·T above kStiffnessLimit: bdf
  plant,           ///< with a gust and actuators, a delay or sensor errors: rk4_hold (the exponential methods cannot)
};

/// The integrator of one integration, as resolved.
struct IntegratorChoice {
  sim::Method method = sim::Method::adams;
  IntegratorReason reason = IntegratorReason::given;
  int substeps = 0;              ///< fixed-step methods: steps per segment
  bool substeps_chosen = false;  ///< rk4_hold's substeps from the loop's stiffness (not given)
  double spectral_radius = 0;    ///< ρ of the loop's Jacobian at x(0) (1/s), when a rule used it (else NaN)
  double segment = 0;            ///< the hold (s): the noise hold, or the output step without noise
  double sample_rate = 0;        ///< > 0: segments are cut at the controller's samples (Hz)
  sim::CvodeOptions cvode;       ///< CVODE's settings (adams, bdf) and the step budget (all)
};

/// The disturbance, as resolved.
struct DisturbanceSettings {
  GustModel model = GustModel::none;
  double sample_time = 0;  ///< noise hold (s)
  std::uint64_t seed = 0;
  // dryden
  double scale_length = 0;           ///< L_w
  double intensity = 0;              ///< σ_w
  bool intensity_from_eq55 = false;  ///< σ_w by Eq. (55) (gust.intensity not given)
  double airspeed = 0;               ///< V_t = |Σ0|
  double span = 0;                   ///< b
  // gauss_markov
  Vector6<double> rms = Vector6<double>::Zero();  ///< [force; moment] rms
  double correlation_time = 0;
};

/// The controller, as run.
struct ControllerSettings {
  bool sampled = false;      ///< the sampled-data controller (else the continuous law)
  double sample_rate = 0;    ///< f_s (Hz)
  SaturationLimitsd limits;  ///< +∞ where unlimited
};

/// The sampled-data controller's counts over a run.
struct SampledRunStatistics {
  long samples = 0;    ///< controller updates, t_k = k/f_s in [0, T]
  long saturated = 0;  ///< updates with at least one axis clamped to controller.limits
  long rejected = 0;   ///< updates whose measurement was rejected (non-finite)
};

/// What `run` computed.
struct RunResult {
  std::string csv;       ///< the whole `run` CSV, metadata lines included
  std::size_t rows = 0;  ///< data rows
  UnitSystem units = UnitSystem::imperial;
  double duration = 0;
  double output_step = 0;
  double weight = 0;     ///< m_s g0 of the plant (the true vehicle): load factor = ‖u_σ‖ / weight
  sim::Metrics metrics;  ///< the closed loop (or the open loop of mode open_loop)
  RunStatistics statistics;
  IntegratorChoice integrator;
  std::optional<sim::Metrics> open_loop;  ///< the open-loop twin under the same gusts
  std::optional<RunStatistics> open_loop_statistics;
  std::optional<IntegratorChoice> twin_integrator;
  DisturbanceSettings disturbance;
  ControllerSettings controller;
  std::optional<SampledRunStatistics> sampled;  ///< the sampled controller's counts
  std::optional<DesignRow> design;              ///< the gains simulated (empty for a mode without gains)
  std::vector<std::string> warnings;
  double csv_seconds = 0;    ///< wall time of formatting the CSV rows (part of the closed loop's)
  double total_seconds = 0;  ///< wall time of compute_run
};

/// What compute_run should do besides the closed loop.
struct RunRequest {
  bool open_loop_twin = true;         ///< also simulate u = 0 under the same gusts (gust scenarios)
  bool csv = true;                    ///< format the time-series CSV (false: metrics only)
  const DesignRow* design = nullptr;  ///< the scenario's design, already computed (else compute_design)
  /// Threads for this one run: > 1 integrates the open-loop twin on a second thread during the
  /// closed loop and formats half the CSV rows there (the same bytes as 1; `nlhinf run --jobs`).
  unsigned jobs = 1;
};

/// The column names of the `run` CSV, in order (docs/csv-format.md).
[[nodiscard]] const std::vector<std::string>& run_columns();

/// Simulates the scenario (and its open-loop twin), and formats the CSV with the standard metadata
/// lines (`overrides` are the --set texts, for `# set:` lines). Throws ScenarioError (exit 3) for
/// a key `run` needs (simulation.duration), Error(numerical_failure) (exit 5) naming the time
/// reached when an integrator fails, and what compute_design throws.
[[nodiscard]] RunResult compute_run(const Scenario& scenario, const std::vector<std::string>& overrides,
                                    const RunRequest& request = {});

/// The summary `run` prints on stderr: metrics (with units), integrator statistics, wall time.
[[nodiscard]] std::string run_summary(const RunResult& result);

}  // namespace nlhinf::cli
