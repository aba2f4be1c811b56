#pragma once
/// @file
/// Errors of the command-line tool and the exit codes of docs/cli.md. Only the tool throws; the
/// real-time core reports a Status. `main` catches every Error and prints its lines on stderr.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace nlhinf::cli {

/// Exit statuses of `nlhinf` (docs/cli.md, "Exit codes").
enum class ExitCode : int {
  ok = 0,
  failure = 1,            ///< anything else (including "not available in this version yet")
  usage = 2,              ///< command-line usage
  invalid_scenario = 3,   ///< parse, schema or value error in a scenario (or vehicle) file
  design_infeasible = 4,  ///< no gains satisfy the design constraint
  numerical_failure = 5,  ///< the integrator (or another numerical method) failed
  file_io = 6,            ///< a file could not be read or written
};

/// Where a value came from: a position in a TOML file, or a `--set KEY=VALUE` override.
struct Location {
  std::string file;        ///< the file as the user named it, or "--set KEY" for an override
  std::size_t line = 0;    ///< 1-based; 0 when there is no position (a command-line override)
  std::size_t column = 0;  ///< 1-based
  /// "FILE:LINE:COL", or just `file` when there is no position.
  [[nodiscard]] std::string str() const;
};

/// One problem in a scenario: printed as "FILE:LINE:COL: KEY: message".
struct Diagnostic {
  Location where;
  std::string key;      ///< dotted key path (e.g. "controller.gamma"); empty when none applies
  std::string message;  ///< what was expected, and what was found
  [[nodiscard]] std::string str() const;
};

/// An error that ends the command: its exit code and one or more message lines (without the
/// "error: " prefix, which `main` adds).
class Error : public std::runtime_error {
 public:
  Error(ExitCode code, std::string message);
  Error(ExitCode code, std::vector<std::string> lines);

  [[nodiscard]] ExitCode code() const noexcept { return code_; }
  [[nodiscard]] const std::vector<std::string>& lines() const noexcept { return lines_; }

 private:
  ExitCode code_;
  std::vector<std::string> lines_;
};

/// Every problem found in a scenario (exit 3), in file order.
class ScenarioError : public Error {
 public:
  explicit ScenarioError(std::vector<Diagnostic> diagnostics);
  [[nodiscard]] const std::vector<Diagnostic>& diagnostics() const noexcept { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

}  // namespace nlhinf::cli
