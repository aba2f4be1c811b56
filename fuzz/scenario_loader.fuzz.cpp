// libFuzzer target: the scenario loader (apps/nlhinf/cli/scenario.cpp) on arbitrary text.
//
// The input is the text of a scenario file, loaded as if it were <NLHINF_FUZZ_SCENARIO_DIR>/fuzz.toml
// (data/scenarios/), so `vehicle.file = "../vehicles/f16.toml"` in a seed resolves to a real vehicle
// file. The loader only reads files; it never writes one.
//
// The oracle, besides the sanitizers (ASan, UBSan, every finding fatal): loading either returns a
// Scenario or throws nlhinf::cli::Error (a ScenarioError, exit 3, or a file error, exit 6) whose
// message lines are not empty. Any other exception escapes and libFuzzer reports it as a crash —
// `nlhinf` would print it as an internal error (exit 1) instead of naming the problem.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

#include <toml++/toml.h>

#include "cli/errors.hpp"
#include "cli/scenario.hpp"

namespace {

namespace fs = std::filesystem;

const std::string& display_path() {
  static const std::string path = std::string(NLHINF_FUZZ_SCENARIO_DIR) + "/fuzz.toml";
  return path;
}

/// Whether vehicle.file names a device, FIFO or socket (/dev/stdin, /dev/zero, ...): reading one
/// could block or take the loader's whole 16 MiB budget per input. The loader handles them (it
/// bounds the read), but they are no scenario text and only make fuzzing stall; skip such inputs.
bool names_special_file(std::string_view text) {
  toml::table parsed;
  try {
    parsed = toml::parse(text);
  } catch (const toml::parse_error&) {
    return false;  // the loader reports it
  }
  const std::optional<std::string> file = parsed["vehicle"]["file"].value<std::string>();
  if (!file) return false;
  fs::path resolved(*file);
  if (!resolved.is_absolute()) resolved = fs::path(display_path()).parent_path() / resolved;
  std::error_code ec;
  const fs::file_status st = fs::status(resolved, ec);
  if (ec || !fs::exists(st)) return false;
  return !fs::is_regular_file(st) && !fs::is_directory(st);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (names_special_file(text)) return 0;
  try {
    const nlhinf::cli::Scenario s = nlhinf::cli::load_scenario_text(text, display_path());
    (void)s.where("controller.gamma");
  } catch (const nlhinf::cli::ScenarioError& e) {
    if (e.diagnostics().empty()) std::abort();  // a ScenarioError names at least one problem
    for (const auto& d : e.diagnostics())
      if (d.str().empty() || d.message.empty()) std::abort();
  } catch (const nlhinf::cli::Error& e) {
    if (e.lines().empty()) std::abort();
    for (const auto& line : e.lines())
      if (line.empty()) std::abort();
  }
  return 0;
}
