#pragma once
/// @file
/// The subcommands of `nlhinf`, independent of the command-line parser. Each loads and validates
/// the scenario, computes everything, and only then writes its output, so a failing command
/// never creates (or changes) its output file. Errors are thrown as Error / ScenarioError.

#include <iosfwd>
#include <string>
#include <vector>

#include "cli/scenario.hpp"

namespace nlhinf::cli {

/// What every subcommand takes.
struct CommandOptions {
  std::string scenario;           ///< the scenario file
  std::string output = "-";       ///< -o FILE; "-" or empty = standard output
  std::vector<std::string> sets;  ///< --set KEY=VALUE, in order
};

/// The --set texts of `options`, parsed (Error(usage) for one without '=').
[[nodiscard]] std::vector<Override> parsed_overrides(const CommandOptions& options);

/// `nlhinf check`: validate only; prints "ok" on standard output. Warns on `warnings` when
/// controller.sample_rate cannot hold any certified design of the scenario's mode.
void run_check(const CommandOptions& options, std::ostream& warnings);

/// `nlhinf design`: the `design` CSV (header + one row). Warnings go to `warnings`.
void run_design(const CommandOptions& options, std::ostream& warnings);

/// `nlhinf run`: the `run` CSV (after the whole simulation succeeded: a failing run writes no
/// file); the summary (metrics, integrator statistics, wall time) and warnings go to `summary`.
/// `jobs` threads for the run (RunRequest::jobs; 0 = 2 when the machine has two cores or more).
void run_run(const CommandOptions& options, unsigned jobs, std::ostream& summary);

/// `nlhinf linearize`: A, B1, B2 of Eq. (15) as `matrix,row,col,value`.
void run_linearize(const CommandOptions& options);

/// `nlhinf margins`: the `margins` CSV (analysis/margins.hpp, docs/cli.md); warnings (an
/// uncertified design, an unstable loop) go to `warnings`.
void run_margins(const CommandOptions& options, std::ostream& warnings);

}  // namespace nlhinf::cli
