// nlhinf: the command-line front end (CLI11). Everything else lives in the nlhinf_cli library;
// this file declares each subcommand with its own options and its work (a CLI11 callback), and
// turns every error into one message per line on stderr and the exit code of docs/cli.md.

#include <cstring>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <nlhinf/version.hpp>

#include "cli/commands/commands.hpp"
#include "cli/commands/sweep.hpp"
#include "cli/errors.hpp"
#include "cli/scenario_schema.hpp"

namespace {

using nlhinf::cli::CommandOptions;
using nlhinf::cli::ExitCode;

constexpr const char* kFooter =
    "Exit codes: 0 ok, 2 command-line usage, 3 invalid scenario, 4 design infeasible, 5 numerical failure,\n"
    "6 file I/O, 1 anything else. 'nlhinf COMMAND --help' describes a command; the contract is docs/cli.md,\n"
    "the scenario keys docs/scenario-format.md, the CSV columns docs/csv-format.md.";

/// Prints each line of an error as "error: LINE" and returns its exit code.
int report(const nlhinf::cli::Error& e) {
  for (const std::string& line : e.lines()) std::cerr << "error: " << line << '\n';
  return static_cast<int>(e.code());
}

/// The options every command that reads a scenario has: SCENARIO, --set, and -o when it writes a CSV.
void add_scenario_options(CLI::App& command, CommandOptions& options, bool with_output) {
  command.add_option("scenario", options.scenario, "The scenario file (TOML, docs/scenario-format.md)")
      ->required()
      ->type_name("SCENARIO");
  if (with_output)
    command
        .add_option("-o,--output", options.output,
                    "Write the CSV to FILE, atomically (no partial file, ever); '-' or none = standard output")
        ->type_name("FILE");
  command
      .add_option("--set", options.sets,
                  "Override a scalar or array key before validation, VALUE in TOML syntax "
                  "(--set controller.gamma=2.5, --set 'controller.design=\"bounds\"'); repeatable")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
}

const std::vector<std::string> kCommands{"check", "design", "run", "sweep", "linearize", "margins"};

/// "unknown command 'rn' (did you mean 'run'?)", for a first argument that is no command.
std::string unknown_command(const std::string& name) {
  std::string best;
  std::size_t best_distance = 3;
  for (const std::string& c : kCommands) {
    const std::size_t d = nlhinf::cli::edit_distance(name, c);
    if (d < best_distance) {
      best = c;
      best_distance = d;
    }
  }
  std::string text = "unknown command '" + name + "'";
  text +=
      best.empty() ? " (commands: check, design, run, sweep, linearize, margins)" : " (did you mean '" + best + "'?)";
  return text;
}

int run(int argc, char** argv) {
  CLI::App app{"nlhinf " NLHINF_VERSION_STRING
               ": nonlinear H-infinity flight control of general 6-DOF motion (Yang & Kung, JGCD 2000)",
               "nlhinf"};
  app.set_version_flag("--version", std::string("nlhinf " NLHINF_VERSION_STRING), "Print the version and exit");
  app.require_subcommand(1);
  app.footer(kFooter);

  CommandOptions options;
  unsigned jobs = 0;
  std::string shard;

  CLI::App* check = app.add_subcommand(
      "check", "Validate a scenario (and every point of its [sweep]); prints \"ok\" or every problem");
  add_scenario_options(*check, options, false);
  check->callback([&] { nlhinf::cli::run_check(options, std::cerr); });

  CLI::App* design = app.add_subcommand(
      "design", "The gains: one CSV row (mode, weights, gains, analytic bounds, lambda_max, J, feasible)");
  add_scenario_options(*design, options, true);
  design->footer(
      "Designs: given, bounds, min_energy, max_convergence (docs/gain-design.md). Exit 4, with the best\n"
      "point still written, when an optimizing design cannot meet its request.");
  design->callback([&] { nlhinf::cli::run_design(options, std::cerr); });

  CLI::App* run_command = app.add_subcommand(
      "run", "Simulate the closed loop: the time-series CSV; metrics and integrator statistics on stderr");
  add_scenario_options(*run_command, options, true);
  run_command
      ->add_option("-j,--jobs", jobs,
                   "Threads (default 0 = 2 on a machine with two cores or more): the open-loop twin and half the "
                   "CSV formatting on the second; the output does not depend on it")
      ->type_name("N");
  run_command->footer("Integrators and their defaults, outputs and metrics: docs/simulation.md.");
  run_command->callback([&] { nlhinf::cli::run_run(options, jobs, std::cerr); });

  CLI::App* sweep = app.add_subcommand(
      "sweep", "Every combination of [sweep] values x seeds x designs: one CSV row of metrics per point");
  add_scenario_options(*sweep, options, true);
  sweep->add_option("-j,--jobs", jobs, "Worker threads (default 0 = every core); the output does not depend on it")
      ->type_name("N");
  sweep
      ->add_option("--shard", shard,
                   "Run only the K-th of N contiguous parts of the points; the outputs of shards 1..N concatenated "
                   "in order are the whole sweep byte for byte (only shard 1 writes the header)")
      ->type_name("K/N");
  sweep->footer("On a terminal a progress bar is drawn on stderr. Point order: value, then seed, then design.");
  sweep->callback([&] { nlhinf::cli::run_sweep(options, jobs, shard, std::cerr); });

  CLI::App* linearize =
      app.add_subcommand("linearize", "A, B1, B2 of Eq. (15) at the trim, physical units: matrix,row,col,value");
  add_scenario_options(*linearize, options, true);
  linearize->callback([&] { nlhinf::cli::run_linearize(options); });

  CLI::App* margins = app.add_subcommand(
      "margins",
      "Stability margins at the trim, loop broken at the plant input: gain, phase, delay and disk margins per "
      "channel and for all six at once (one CSV row each)");
  add_scenario_options(*margins, options, true);
  margins->footer("Columns and definitions: docs/cli.md; the plant analysed: [plant] in docs/scenario-format.md.");
  margins->callback([&] { nlhinf::cli::run_margins(options, std::cerr); });

  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    for (const std::string& c : kCommands) known = known || c == argv[1];
    if (!known) {
      std::cerr << "error: " << unknown_command(argv[1]) << "\nRun 'nlhinf --help' for usage.\n";
      return static_cast<int>(ExitCode::usage);
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help, --version
    std::cerr << "error: " << e.what() << "\nRun 'nlhinf --help' for usage.\n";
    return static_cast<int>(ExitCode::usage);
  }
  return static_cast<int>(ExitCode::ok);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const nlhinf::cli::Error& e) {
    return report(e);
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory\n";
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
  } catch (...) {
    std::cerr << "error: unknown failure\n";
  }
  return static_cast<int>(ExitCode::failure);
}
