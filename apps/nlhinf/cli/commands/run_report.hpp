#pragma once
/// @file
/// The text of a run, made from its typed result where it is written: the `#` metadata lines of
/// the `run` CSV and the summary on stderr (docs/csv-format.md, docs/simulation.md). Nothing
/// reads this text back.

#include <string>
#include <vector>

#include <nlhinf/core/units.hpp>

#include "cli/commands/run.hpp"
#include "cli/scenario.hpp"

namespace nlhinf::cli {

/// "rk4_hold, 18 substeps per 0.01 s hold (chosen from the loop's stiffness), max_steps = …".
[[nodiscard]] std::string describe(const IntegratorChoice& integrator);
/// "dryden (Eq. 56 of the Eq. 54 gust velocities), L_w = 1750 ft, …".
[[nodiscard]] std::string describe(const DisturbanceSettings& disturbance, UnitSystem units);
/// "continuous law", or the sampled controller's rate and limits.
[[nodiscard]] std::string describe(const ControllerSettings& controller, UnitSystem units);
/// The true vehicle of [plant]: the model or its m_s and ‖I_M‖, the actuators per channel, the
/// delay, the [sensor] errors.
[[nodiscard]] std::string describe(const PlantSpec& plant);

/// The metadata lines of the `run` CSV (without "# "), from what the run resolved so far (its
/// design, disturbance, controller and integrator).
[[nodiscard]] std::vector<std::string> run_metadata(const Scenario& scenario, const std::vector<std::string>& overrides,
                                                    const RunResult& result);

}  // namespace nlhinf::cli
