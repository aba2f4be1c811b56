// check, design, run, linearize and margins: load, compute, then write.
#include <algorithm>
#include <ostream>
#include <thread>

#include "cli/commands/commands.hpp"
#include "cli/commands/design.hpp"
#include "cli/commands/linearize.hpp"
#include "cli/commands/margins.hpp"
#include "cli/commands/run.hpp"
#include "cli/commands/sweep.hpp"
#include "cli/number_format.hpp"
#include "cli/output.hpp"
#include "cli/scenario.hpp"

namespace nlhinf::cli {
namespace {

Scenario load(const CommandOptions& o) { return load_scenario(o.scenario, parsed_overrides(o)); }

void write_table(const CommandOptions& o, UnitSystem units, const CsvTable& table) {
  // Metadata first; the table arrives without comments.
  CsvTable out(table.columns());
  add_standard_metadata(out, o.scenario, o.sets, units);
  for (const auto& row : table.rows()) out.add_row(row);
  write_output(o.output, out.str());
}

}  // namespace

std::vector<Override> parsed_overrides(const CommandOptions& options) {
  std::vector<Override> overrides;
  overrides.reserve(options.sets.size());
  for (const std::string& s : options.sets) overrides.push_back(parse_override(s));
  return overrides;
}

void run_check(const CommandOptions& options, std::ostream& warnings) {
  const std::vector<Override> overrides = parsed_overrides(options);
  const Scenario scenario = load_scenario(options.scenario, overrides);
  // What `sweep` would refuse, refused here too: every point of the [sweep] table.
  if (scenario.sweep) (void)load_sweep_points(options.scenario, overrides, scenario);
  write_output("-", "ok\n");
  if (scenario.controller.sample_rate && has_certificate(scenario.controller.mode)) {
    const std::string warning = sample_rate_warning(scenario, certificate_price(scenario));
    if (!warning.empty()) warnings << "warning: " << warning << '\n';
  }
}

void run_design(const CommandOptions& options, std::ostream& warnings) {
  const Scenario scenario = load(options);
  DesignRow row = compute_design(scenario);
  if (!row.timing) time_design(scenario, row);
  write_table(options, scenario.units, design_table(row));
  if (row.limit) {
    const std::string rate = sample_rate_warning(scenario, *row.limit);
    if (!rate.empty()) warnings << "warning: " << rate << '\n';
  }
  const std::string warning = design_warning(row);
  if (!warning.empty()) warnings << "warning: " << warning << '\n';
}

void run_run(const CommandOptions& options, unsigned jobs, std::ostream& summary) {
  const Scenario scenario = load(options);
  RunRequest request;
  request.jobs = jobs > 0 ? jobs : std::min(2u, std::max(1u, std::thread::hardware_concurrency()));
  const RunResult result = compute_run(scenario, options.sets, request);
  write_output(options.output, result.csv);
  summary << run_summary(result);
}

void run_linearize(const CommandOptions& options) {
  const Scenario scenario = load(options);
  write_table(options, scenario.units, linearize_table(scenario));
}

void run_margins(const CommandOptions& options, std::ostream& warnings) {
  const Scenario scenario = load(options);
  const MarginsResult result = compute_margins(scenario);
  CsvTable out(result.table.columns());
  add_standard_metadata(out, options.scenario, options.sets, scenario.units);
  for (const std::string& line : margins_metadata(scenario, result)) out.add_comment(line);
  for (const auto& row : result.table.rows()) out.add_row(row);
  write_output(options.output, out.str());
  if (result.design) {
    const std::string warning = design_warning(*result.design);
    if (!warning.empty()) warnings << "warning: " << warning << '\n';
  }
  if (!result.stable)
    warnings << "warning: the linearized closed loop is not stable (spectral abscissa "
             << format_number(result.spectral_abscissa) << " 1/s, or the delay exceeds its margin): its margins "
             << "do not apply\n";
}

}  // namespace nlhinf::cli
