#include "cli/errors.hpp"

#include <utility>

namespace nlhinf::cli {
namespace {

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& line : lines) {
    if (!out.empty()) out += '\n';
    out += line;
  }
  return out;
}

std::vector<std::string> diagnostic_lines(const std::vector<Diagnostic>& diagnostics) {
  std::vector<std::string> lines;
  lines.reserve(diagnostics.size());
  for (const Diagnostic& d : diagnostics) lines.push_back(d.str());
  return lines;
}

}  // namespace

std::string Location::str() const {
  if (line == 0) return file;
  return file + ':' + std::to_string(line) + ':' + std::to_string(column);
}

std::string Diagnostic::str() const {
  std::string out = where.str();
  if (!out.empty()) out += ": ";
  // "--set KEY" already names the key.
  if (!key.empty() && !(where.line == 0 && where.file == "--set " + key)) out += key + ": ";
  return out + message;
}

Error::Error(ExitCode code, std::string message) : Error(code, std::vector<std::string>{std::move(message)}) {}

Error::Error(ExitCode code, std::vector<std::string> lines)
    : std::runtime_error(join_lines(lines)), code_(code), lines_(std::move(lines)) {}

ScenarioError::ScenarioError(std::vector<Diagnostic> diagnostics)
    : Error(ExitCode::invalid_scenario, diagnostic_lines(diagnostics)), diagnostics_(std::move(diagnostics)) {}

}  // namespace nlhinf::cli
