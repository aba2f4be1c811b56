#pragma once
/// @file
/// Every key a scenario file may hold (docs/scenario-format.md), with its type and, for a number,
/// the rule a single value must obey. The rules are the library's own (validate_mass,
/// validate_weight, sim::is_positive_time, …): the schema names them, it does not restate them.
/// Checks that involve several keys (γ > ρu, the trim each mode needs, output_step ≤ duration, …)
/// are the library's too; scenario.cpp maps their statuses to keys. This header does not need
/// toml++.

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
  channels,       ///< a number (every channel) or an array of 6 (fx, fy, fz, l, m, n)
  integer_array,  ///< an array of integers
  string_array,   ///< an array of strings (each one of `choices` when not empty)
  scalar_array,   ///< an array of values of the key that `sweep.parameter` names
  distributions,  ///< a table from key paths to { normal = [mean, sd] } or { uniform = [low, high] } (sweep.random)
};

/// A rule a single number must obey: the function that decides it (from the library that owns the
/// rule) and how messages say it ("> 0").
struct NumberRule {
  const char* text;         ///< e.g. "> 0"; appended to "a number"
  bool (*holds)(double x);  ///< x is finite when asked
};

/// One scenario key.
struct KeySpec {
  std::string_view path;  ///< dotted path, e.g. "controller.gamma"
  ValueKind kind;
  const NumberRule* rule = nullptr;       ///< numbers (and the elements of number arrays); nullptr: any finite value
  std::vector<std::string_view> choices;  ///< allowed strings (string / string_array kinds)
  bool sweepable = false;                 ///< may be named by sweep.parameter
  bool vehicle_file = false;              ///< may appear in a vehicle file's [vehicle] table
};

/// All keys, tables included, in the order of docs/scenario-format.md.
[[nodiscard]] const std::vector<KeySpec>& scenario_keys();

/// The key at `path`, or nullptr.
[[nodiscard]] const KeySpec* find_key(std::string_view path);

/// "a number > 0", "one of \"adams\", \"bdf\", \"rk4_hold\"", "an array of 3 numbers", ...
[[nodiscard]] std::string describe_expected(const KeySpec& spec);

/// Whether x obeys the spec's rule (x is assumed finite).
[[nodiscard]] bool in_range(const KeySpec& spec, double x);

/// Whether s is one of the spec's choices (true when it has none).
[[nodiscard]] bool is_choice(const KeySpec& spec, std::string_view s);

/// A hint for a string that is not one of the spec's choices: "did you mean \"bounds\"?" when
/// one is close, else empty.
[[nodiscard]] std::string choice_hint(const KeySpec& spec, std::string_view value);

/// Optimal-string-alignment edit distance (insertions, deletions, substitutions, transpositions).
[[nodiscard]] std::size_t edit_distance(std::string_view a, std::string_view b);

/// A hint for an unknown key path: "did you mean 'gamma'?" (nearest key of the same table), or
/// "did you mean 'controller.gamma'?" (nearest key anywhere), or the list of keys the table takes.
/// `leaves_only` restricts the candidates to non-table keys (for --set); `full_paths` always
/// suggests the whole dotted path (for values that name a key, like sweep.parameter).
[[nodiscard]] std::string unknown_key_hint(std::string_view path, bool leaves_only = false, bool full_paths = false);

}  // namespace nlhinf::cli
