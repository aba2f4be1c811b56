// nlhinf: the command-line front end (CLI11). Everything else lives in the nlhinf_cli library;
// this file parses the command line, dispatches, and turns every error into one message per line
// on stderr and the exit code of CONTRACT.md.

#include <exception>
#include <iostream>
#include <new>
#include <string>

#include <CLI/CLI.hpp>

#include <nlhinf/version.hpp>

#include "cli/commands/commands.hpp"
#include "cli/commands/sweep.hpp"
#include "cli/errors.hpp"

namespace {

using nlhinf::cli::CommandOptions;
using nlhinf::cli::ExitCode;

constexpr const char* kFooter = R"(Exit codes: 0 ok, 2 command-line usage, 3 invalid scenario (parse, schema, value),
4 design infeasible, 5 numerical failure, 6 file I/O, 1 anything else.

Output: without -o, or with -o -, the CSV goes to standard output. A file is written atomically
(temporary file in the same folder, then rename): a failed run never leaves a partial file.
Numbers are printed in shortest round-trip form; an empty field means "not applicable".

Scenario semantics (see docs/ and CONTRACT.md):
  vehicle    mass, inertia {xx, yy, zz, xy, xz, yz} (products enter I_M with a minus sign);
             file = "PATH" loads a [vehicle] table relative to the scenario; keys beside it override.
  trim       velocity (required), body_rate (default 0), reference_speed (default U0; required
             when U0 <= 0, e.g. the rotor tip speed in hover).
  controller mode: velocity_body_rate | velocity_attitude (trim.body_rate = 0) | hover and
             hover_velocity_only (trim = 0) | open_loop. gamma and rho_u required (gamma > rho_u),
             rho_sigma/rho_omega/rho_eta default 1. gains = normalized (default, Sec. VII.B) |
             physical: the units of c_sigma, c_omega, c_omega_eps. design = given (the gains the
             mode uses, each > 0) | bounds (margin > 1 times each analytic bound, C_sigma first,
             then C_omega_eps, then C_omega, in the problem of `gains`) | min_energy (least J with
             lambda_max_bar <= beta < 0) | max_convergence (least lambda_max_bar with J = energy);
             the optimizing designs work in normalized units (Sec. VII.B) and exit 4, still
             printing the best point with feasible = 0, when the request cannot be met.
  design CSV bound_c_* are normalized; lambda_max is the certificate's largest eigenvalue in
             physical units, lambda_max_bar in normalized units; J = norm of the barred gains;
             feasible = 1 when the certificate is negative (in the units of `gains` for given and
             bounds) and the requested beta or energy is met.
  run        the gains `design` prints; simulation.duration required; output_step default 0.01 s;
             gust.model none (d = 0) | dryden (Eq. 56; needs vehicle.span, gust.scale_length,
             |trim.velocity| > 0) | gauss_markov (force_intensity, moment_intensity, correlation_time:
             body-axis force/moment disturbances, for hover); noise held gust.sample_time (0.01 s),
             seed gust.seed (1). simulation.method: adams | bdf (CVODE, default without gust) |
             rk4_hold (default with a gust; substeps default from the loop's stiffness); rtol 1e-8,
             atol 1e-10, max_step, initial_step, max_steps (10000000, the whole run). Metrics on
             stderr: rms h1, L2 gain sqrt(int z'z / int d'd) normalized (and for u = 0, same gusts).)";

/// Prints each line of an error as "error: LINE" and returns its exit code.
int report(const nlhinf::cli::Error& e) {
  for (const std::string& line : e.lines()) std::cerr << "error: " << line << '\n';
  return static_cast<int>(e.code());
}

void add_common_options(CLI::App& command, CommandOptions& options, bool with_output) {
  command.add_option("scenario", options.scenario, "The scenario file (TOML)")->required()->type_name("SCENARIO");
  if (with_output)
    command.add_option("-o,--output", options.output, "Write the CSV to FILE (atomically); '-' = standard output")
        ->type_name("FILE");
  command
      .add_option("--set", options.sets,
                  "Override a scalar or array key before validation, VALUE in TOML syntax "
                  "(e.g. --set controller.gamma=2.5, --set 'controller.design=\"bounds\"'); repeatable")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
}

int run(int argc, char** argv) {
  CLI::App app{"nlhinf " NLHINF_VERSION_STRING
               ": nonlinear H-infinity flight control of general 6-DOF motion (Yang & Kung, JGCD 2000)",
               "nlhinf"};
  app.set_version_flag("--version", std::string("nlhinf " NLHINF_VERSION_STRING), "Print the version and exit");
  app.require_subcommand(1);
  app.footer(kFooter);

  CommandOptions options;
  CLI::App* check = app.add_subcommand("check", "Validate a scenario only; prints \"ok\" or every problem found");
  add_common_options(*check, options, false);
  CLI::App* design = app.add_subcommand(
      "design",
      "Design or analyse the gains: one CSV header and one row (mode, weights, gains, bounds, lambda_max, J)");
  add_common_options(*design, options, true);
  CLI::App* run_command = app.add_subcommand(
      "run",
      "Simulate the closed loop: the time-series CSV (t, states, controls, disturbances, gusts, h1, E); "
      "a summary of metrics and integrator statistics on stderr");
  add_common_options(*run_command, options, true);
  unsigned run_jobs = 0;
  run_command
      ->add_option("-j,--jobs", run_jobs,
                   "Threads (default 0 = 2 on a machine with two cores or more): the open-loop twin and half the "
                   "CSV formatting on the second; the output does not depend on it")
      ->type_name("N");
  CLI::App* sweep = app.add_subcommand(
      "sweep",
      "Run every combination of [sweep] values x seeds x designs: one CSV row of metrics per point "
      "(rms h1, L2 gain, closed and open loop), in a stable order; a progress bar on stderr when it is a terminal");
  add_common_options(*sweep, options, true);
  unsigned jobs = 0;
  std::string shard;
  sweep->add_option("-j,--jobs", jobs, "Worker threads (default 0 = every core); the output does not depend on it")
      ->type_name("N");
  sweep
      ->add_option("--shard", shard,
                   "Run only the K-th of N contiguous parts of the points; concatenating the outputs of shards 1..N "
                   "in order (cat) gives the whole sweep byte for byte (only shard 1 writes the header)")
      ->type_name("K/N");
  CLI::App* linearize =
      app.add_subcommand("linearize", "A, B1, B2 of Eq. (15) at the trim, physical units: matrix,row,col,value");
  add_common_options(*linearize, options, true);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help, --version
    std::cerr << "error: " << e.what() << "\nRun 'nlhinf --help' for usage.\n";
    return static_cast<int>(ExitCode::usage);
  }

  if (check->parsed()) {
    nlhinf::cli::run_check(options);
  } else if (design->parsed()) {
    nlhinf::cli::run_design(options, std::cerr);
  } else if (run_command->parsed()) {
    nlhinf::cli::run_run(options, run_jobs, std::cerr);
  } else if (sweep->parsed()) {
    nlhinf::cli::run_sweep(options, jobs, shard, std::cerr);
  } else if (linearize->parsed()) {
    nlhinf::cli::run_linearize(options);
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
