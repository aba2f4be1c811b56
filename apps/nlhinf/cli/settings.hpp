#pragma once
/// @file
/// The one place the defaults of a run are applied (docs/simulation.md, "Scenario keys"): what a
/// scenario leaves out of [simulation] and [gust] gets its value here, for `run`, `sweep` and the
/// loader's checks alike. What depends on the loop itself (the integrator of a run that does not
/// name one, rk4_hold's substeps) is chosen where the loop exists, by the rules of
/// cli/commands/run_loop.hpp (choose_integrator), and recorded in the run's typed result.

#include <cstdint>

#include <nlhinf/sim/options.hpp>

#include "cli/scenario.hpp"

namespace nlhinf::cli {

/// The default noise hold (gust.sample_time), s.
inline constexpr double kDefaultSampleTime = 0.01;
/// The default gust seed (gust.seed).
inline constexpr std::int64_t kDefaultSeed = 1;
/// The default output step: min(kDefaultOutputStep, T), s.
inline constexpr double kDefaultOutputStep = 0.01;

/// A scenario's run settings with every static default applied.
struct RunSettings {
  /// duration, output_step, hold (0 without a gust), the CVODE options; method and substeps as
  /// given (else placeholders: method_given / substeps_given say which).
  sim::SimulationOptions options;
  double sample_time = kDefaultSampleTime;  ///< gust.sample_time (the hold when there is a gust)
  std::uint64_t seed = kDefaultSeed;        ///< gust.seed
  bool method_given = false;                ///< simulation.method given (else choose_integrator decides)
  bool substeps_given = false;              ///< simulation.substeps given (else choose_integrator decides)
};

/// The settings of `scenario` (its simulation.duration must be given; 0 otherwise).
[[nodiscard]] RunSettings resolve_settings(const Scenario& scenario);

}  // namespace nlhinf::cli
