#include "cli/commands/margins.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <nlhinf/analysis/loop_linearization.hpp>
#include <nlhinf/analysis/margins.hpp>
#include <nlhinf/control/modes.hpp>

#include "cli/commands/run_report.hpp"
#include "cli/errors.hpp"
#include "cli/number_format.hpp"

namespace nlhinf::cli {
namespace {

/// A margin as the CSV prints it: `inf` / `-inf` where there is none, empty where not applicable.
std::string field(double x) { return std::isnan(x) ? std::string() : format_number(x); }

std::vector<std::string> row_of(const char* name, const analysis::LoopMargins<double>& m) {
  return {name,
          field(m.crossover_rad_s),
          field(m.phase_margin_deg),
          field(m.gain_margin_db),
          field(m.gain_margin_low_db),
          field(m.delay_margin_s),
          field(m.disk_alpha),
          field(m.disk_gain_margin_db),
          field(m.disk_phase_margin_deg)};
}

}  // namespace

const std::vector<std::string>& margins_columns() {
  static const std::vector<std::string> columns{"loop",           "crossover_rad_s",     "phase_margin_deg",
                                                "gain_margin_db", "gain_margin_low_db",  "delay_margin_s",
                                                "disk_alpha",     "disk_gain_margin_db", "disk_phase_margin_deg"};
  return columns;
}

MarginsResult compute_margins(const Scenario& s) {
  MarginsResult result{CsvTable(margins_columns()), false, 0, 0, std::nullopt};
  const ModeInfo info = mode_info(s.controller.mode);
  ControlGains<double> gains;
  if (info.gains.count() > 0) {
    const DesignRow row = compute_design(s);  // exactly the gains `nlhinf design` prints
    result.design = row;
    gains = ControlGains<double>{row.c_sigma.value_or(0), row.c_omega.value_or(0), row.c_omega_eps.value_or(0)};
  }
  const analysis::LinearLoop<double> loop = visit_mode(s.controller.mode, [&](auto tag) {
    using Mode = typename decltype(tag)::template type<double>;
    const auto mode = Mode::create(s.vehicle.body, s.trim.trim, s.controller.weights, gains);
    if (!mode.ok())
      throw Error(ExitCode::failure,
                  std::string("internal error: the core refused the mode: ") + describe(mode.status()));
    return analysis::linearize_loop(mode.value(), s.plant.plant);
  });
  if (!loop.valid())
    throw Error(ExitCode::numerical_failure,
                s.where("controller").str() + ": controller: the linearized loop is not finite (gains or plant)");
  result.states = loop.states();
  const analysis::LoopStability<double> stability = analysis::closed_loop_stability(loop);
  result.stable = stability.stable;
  result.spectral_abscissa = stability.spectral_abscissa;
  for (int c = 0; c < 6; ++c) result.table.add_row(row_of(control_channel_name(c), analysis::channel_margins(loop, c)));
  result.table.add_row(row_of("all", analysis::all_channel_margins(loop)));
  return result;
}

std::vector<std::string> margins_metadata(const Scenario& s, const MarginsResult& r) {
  std::vector<std::string> lines;
  std::string loop = "loop: mode " + std::string(s.controller.mode.name()) +
                     " at the trim, broken at the plant input (" + std::to_string(r.states) + " states";
  if (r.design) {
    loop +=
        "; gains c_sigma = " + format_optional(r.design->c_sigma) + ", c_omega = " + format_optional(r.design->c_omega);
    if (r.design->c_omega_eps) loop += ", c_omega_eps = " + format_optional(r.design->c_omega_eps);
    loop += " (physical)";
  }
  loop += ")";
  lines.push_back(loop);
  lines.push_back("plant: " + describe(s.plant));
  lines.push_back(std::string("closed loop: ") + (r.stable ? "stable" : "NOT stable (the margins do not apply)") +
                  ", spectral abscissa of A + BK (delay-free) " + format_number(r.spectral_abscissa) + " 1/s");
  return lines;
}

}  // namespace nlhinf::cli
