#pragma once
/// @file
/// `nlhinf run`: closed-loop simulation of a scenario (docs/simulation.md) — the `run` CSV of
/// CONTRACT.md and the metrics of the summary.
///
/// Semantics (fixed with the lead):
/// - Gains are those `nlhinf design` prints for the scenario (compute_design), in physical units;
///   the simulation runs in physical units; metrics that only mean something normalized (the L2
///   gain, ERRATA 14) are computed in the normalized units of Sec. VII.B.
/// - Laws: velocity_body_rate Eq. (31), velocity_attitude Eq. (45), hover Eqs. (48) + (52),
///   hover_velocity_only Eq. (52) with u_ω = 0 (Fig. 7), open_loop u = 0.
/// - Disturbance: gust.model = "none": d = 0; "dryden": Eq. (56) from the Dryden gust velocities
///   (V_t = |Σ0|, b = vehicle.span, σ_w = gust.intensity or Eq. (55) from gust.scale_length);
///   "gauss_markov": the six Gauss–Markov processes are the body-axis force and moment directly.
/// - With a gust and a controller, the open-loop twin (u = 0) is simulated under the SAME gust
///   realization (seed gust.seed, run 0) for l2_gain_open and rms_h1_open.
/// - Defaults: see `resolve` in run.cpp and docs/simulation.md ("Scenario keys").

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands/design.hpp"
#include "cli/scenario.hpp"

namespace nlhinf::cli {

/// Metrics of one integration (closed loop, or its open-loop twin).
struct RunMetrics {
  double rms_h1 = 0;      ///< sqrt(∫h1² dt / T), physical
  double rms_h1_bar = 0;  ///< sqrt(∫h̄1² dt̄ / T̄), normalized
  double l2_gain = 0;  ///< sqrt(∫z̄ᵀz̄ dt̄ / ∫d̄ᵀd̄ dt̄), normalized (ERRATA 14); NaN when ∫d̄ᵀd̄ = 0
  double z_energy = 0;              ///< ∫z̄ᵀz̄ dt̄, z̄ = [h̄1; ρu ū]
  double d_energy = 0;              ///< ∫d̄ᵀd̄ dt̄
  double peak_h1 = 0;               ///< max of h1 over the output times, physical
  double peak_h1_bar = 0;           ///< the same, normalized
  double final_sigma = 0;           ///< ‖σ(T)‖
  double final_omega = 0;           ///< ‖ω(T)‖
  double final_attitude_deg = 0;    ///< D(T) = 2 arccos|η| in degrees (NaN without attitude state)
  double final_lyapunov = 0;        ///< E(x(T)), physical (NaN without a Lyapunov function)
  double max_quaternion_drift = 0;  ///< max over the output times of |‖q‖ − 1|
};

/// Integrator counters of one integration.
struct RunStatistics {
  long steps = 0;
  long rhs_evaluations = 0;
  long jacobian_rhs_evaluations = 0;
  long holds = 0;
  long restarts = 0;
  double wall_seconds = 0;  ///< never written to the CSV
};

/// The sampled-data controller's counts over a run (controller.sample_rate given).
struct SampledRunStatistics {
  double sample_rate = 0;  ///< f_s (Hz)
  long samples = 0;        ///< controller updates, t_k = k/f_s in [0, T]
  long saturated = 0;      ///< updates with at least one axis clamped to controller.limits
  long rejected = 0;       ///< updates whose measurement was rejected (non-finite)
};

/// What `run` computed.
struct RunResult {
  std::string csv;       ///< the whole `run` CSV, metadata lines included
  std::size_t rows = 0;  ///< data rows
  RunMetrics metrics;    ///< the closed loop (or the open loop of mode open_loop)
  RunStatistics statistics;
  std::optional<RunMetrics> open_loop;  ///< the open-loop twin under the same gusts
  std::optional<RunStatistics> open_loop_statistics;
  std::string integrator;       ///< e.g. "rk4_hold, 18 substeps per 0.01 s hold"
  std::string twin_integrator;  ///< the open-loop twin's (its own default substeps)
  std::string disturbance;      ///< e.g. "dryden, L_w = 1750 ft, sigma_w = 21 ft/s (Eq. 55), seed 1"
  double duration = 0;
  double csv_seconds = 0;                       ///< wall time of formatting the CSV rows (part of the closed loop's)
  double total_seconds = 0;                     ///< wall time of compute_run
  std::vector<std::string> warnings;            ///< e.g. keys the mode ignores
  std::optional<DesignRow> design;              ///< the gains simulated (empty for mode open_loop)
  std::string controller;                       ///< "continuous law" or the sampled controller's rate and limits
  std::optional<SampledRunStatistics> sampled;  ///< the sampled controller's counts (controller.sample_rate)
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

/// The CONTRACT.md column names of the `run` CSV, in order.
[[nodiscard]] const std::vector<std::string>& run_columns();

/// Simulates the scenario (and its open-loop twin), and formats the CSV with the standard metadata
/// lines (`overrides` are the --set texts, for `# set:` lines). Throws ScenarioError (exit 3) for
/// a key `run` needs (simulation.duration), Error(numerical_failure) (exit 5) naming the time
/// reached when an integrator fails, and what compute_design throws.
/// `open_loop_twin = false` skips the twin (no l2_gain_open; for benchmarks).
[[nodiscard]] RunResult compute_run(const Scenario& scenario, const std::vector<std::string>& overrides = {},
                                    bool open_loop_twin = true);
/// The same with every option of RunRequest.
[[nodiscard]] RunResult compute_run(const Scenario& scenario, const std::vector<std::string>& overrides,
                                    const RunRequest& request);

/// The summary `run` prints on stderr: metrics, integrator statistics, wall time.
[[nodiscard]] std::string run_summary(const RunResult& result);

}  // namespace nlhinf::cli
