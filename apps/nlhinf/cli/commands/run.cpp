// `nlhinf run`: the run's settings, the design, then the loops of the mode (run_loop.hpp, in the
// translation unit of its part: run_part.inc).
#include "cli/commands/run.hpp"

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands/design.hpp"
#include "cli/commands/run_loop.hpp"
#include "cli/number_format.hpp"

namespace nlhinf::cli {

namespace run_detail {

[[noreturn]] void integrator_failed(const Scenario& s, const sim::SimulationReport& r, double duration,
                                    const char* which) {
  std::string text = s.where("simulation").str() +
                     ": simulation: the integrator failed at t = " + format_number(r.time) + " s (of " +
                     format_number(duration) + " s)" + which + ": " + sim::describe(r.status);
  if (r.flag != 0) text += " (CVODE flag " + std::to_string(r.flag) + ")";
  if (!r.message.empty()) text += ": " + r.message;
  if (r.status == sim::IntegrationStatus::too_many_steps)
    text += "; raise simulation.max_steps (" + std::to_string(resolve_settings(s).options.cvode.max_steps) + ")";
  throw Error(ExitCode::numerical_failure, text);
}

}  // namespace run_detail

using namespace run_detail;

const std::vector<std::string>& run_columns() {
  static const std::vector<std::string> columns{"t",  "u",  "v",  "w",   "p",    "q",    "r",    "U",  "V",  "W",
                                                "P",  "Q",  "R",  "eta", "eps1", "eps2", "eps3", "fx", "fy", "fz",
                                                "l",  "m",  "n",  "dx",  "dy",   "dz",   "dl",   "dm", "dn", "gu",
                                                "gv", "gw", "gp", "gq",  "gr",   "h1",   "E"};
  return columns;
}

RunResult compute_run(const Scenario& s, const std::vector<std::string>& overrides, const RunRequest& request) {
  const auto start = Clock::now();
  if (!s.simulation.duration)
    throw ScenarioError({Diagnostic{s.where("simulation"), "simulation.duration",
                                    "required key is missing (expected a number > 0: the simulated time in s, "
                                    "which `run` needs)"}});
  if (s.plant.dynamic() && s.simulation.method && sim::is_exponential(*s.simulation.method))
    throw ScenarioError({Diagnostic{s.where("simulation.method"), "simulation.method",
                                    std::string(sim::name_of(*s.simulation.method)) +
                                        " linearizes the loop without actuators, a delay or sensor errors and cannot "
                                        "integrate those of [plant] and [sensor]: use rk4_hold, adams or bdf"}});
  RunResult result;
  result.units = s.units;
  result.weight = s.plant.plant.body.mass() * standard_gravity(s.units);
  const ModeInfo mode = mode_info(s.controller.mode);
  ControlGains<double> gains;
  std::optional<Scenario> designed;  // the scenario with the weights a limited design chose
  if (mode.gains.count() > 0) {
    // Exactly the gains `nlhinf design` prints (a sweep computes each design once and passes it).
    const DesignRow row = request.design != nullptr ? *request.design : compute_design(s);
    result.design = row;
    if (!row.feasible)
      result.warnings.push_back(
          "the gains do not satisfy the certificate (lambda_max_bar = " + format_number(row.lambda_max_bar) +
          " >= 0): the L2-gain bound gamma is not guaranteed for this run");
    for (const std::string& line : row.limit_failures)
      result.warnings.push_back("the design misses an implementation limit: " + line);
    gains = ControlGains<double>{row.c_sigma.value_or(0), row.c_omega.value_or(0), row.c_omega_eps.value_or(0)};
    if (designs_weights(row.design)) {
      designed = s;
      designed->controller.weights = row.weights;  // γ (min_gamma) or the scaled ρ's (max_performance)
    }
  }
  const Scenario& flown = designed ? *designed : s;
  const InitialSpec& i = s.initial;
  Context c{flown,
            overrides,
            resolve_settings(flown),
            Deviation<double>{i.velocity_error, i.rate_error, quaternion_from_euler_degrees(i.attitude_deg)},
            false,
            request.csv,
            result,
            request.jobs};
  result.duration = c.settings.options.duration;
  result.output_step = c.settings.options.output_step;
  c.twin = request.open_loop_twin && s.gust.model != GustModel::none && mode.gains.count() > 0;

  static constexpr void (*parts[])(Context&, const ControlGains<double>&) = {&run_part<0>, &run_part<1>, &run_part<2>,
                                                                             &run_part<3>};
  static_assert(sizeof(parts) / sizeof(parts[0]) == kRunParts);
  parts[s.controller.mode.index() % kRunParts](c, gains);
  result.total_seconds = seconds_since(start);
  return result;
}

}  // namespace nlhinf::cli
