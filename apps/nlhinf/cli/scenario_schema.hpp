#pragma once
/// @file
/// Every key a scenario file may hold (CONTRACT.md, "Scenario file"), with its type and the range
/// a single value must lie in. Checks that involve several keys (γ > ρu, the trim each mode needs,
/// output_step ≤ duration, …) live in scenario.cpp. This header does not need toml++.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace nlhinf::cli {

/// The TOML type a key takes.
enum class ValueKind {
  table,          ///< a table ([section] or inline { ... })
  integer,        ///< a TOML integer
  number,         ///< a finite float or integer (integers are accepted as numbers)
  string,         ///< a string (one of `choices` when that is not empty)
  vector3,        ///< an array of exactly 3 numbers
  integer_array,  ///< an array of integers
  string_array,   ///< an array of strings (each one of `choices` when not empty)
  scalar_array,   ///< an array of values of the key that `sweep.parameter` names
};

/// The range a single number must lie in (every number must also be finite).
enum class Range {
  any,           ///< any finite value
  positive,      ///< > 0
  negative,      ///< < 0 (min_energy's β: λmax ≤ β < 0 is what certifies the design)
  non_negative,  ///< ≥ 0
  above_one,     ///< > 1 (margins: the bounds are strict inequalities)
  at_least_one,  ///< ≥ 1
};

/// One scenario key.
struct KeySpec {
  std::string_view path;  ///< dotted path, e.g. "controller.gamma"
  ValueKind kind;
  Range range = Range::any;
  std::vector<std::string_view> choices;  ///< allowed strings (string / string_array kinds)
  bool sweepable = false;                 ///< may be named by sweep.parameter
  bool vehicle_file = false;              ///< may appear in a vehicle file's [vehicle] table
};

/// All keys, tables included, in the order of CONTRACT.md.
[[nodiscard]] const std::vector<KeySpec>& scenario_keys();

/// The key at `path`, or nullptr.
[[nodiscard]] const KeySpec* find_key(std::string_view path);

/// "a number > 0", "one of \"adams\", \"bdf\", \"rk4_hold\"", "an array of 3 numbers", ...
[[nodiscard]] std::string describe_expected(const KeySpec& spec);

/// Whether x satisfies the spec's range (x is assumed finite).
[[nodiscard]] bool in_range(const KeySpec& spec, double x);

/// Whether s is one of the spec's choices (true when it has none).
[[nodiscard]] bool is_choice(const KeySpec& spec, std::string_view s);

/// Optimal-string-alignment edit distance (insertions, deletions, substitutions, transpositions).
[[nodiscard]] std::size_t edit_distance(std::string_view a, std::string_view b);

/// A hint for an unknown key path: "did you mean 'gamma'?" (nearest key of the same table), or
/// "did you mean 'controller.gamma'?" (nearest key anywhere), or the list of keys the table takes.
/// `leaves_only` restricts the candidates to non-table keys (for --set); `full_paths` always
/// suggests the whole dotted path (for values that name a key, like sweep.parameter).
[[nodiscard]] std::string unknown_key_hint(std::string_view path, bool leaves_only = false, bool full_paths = false);

}  // namespace nlhinf::cli
