#pragma once
/// @file
/// Numbers as the CSV files print them (docs/cli.md): the shortest text that reads back to the
/// same double, from std::to_chars — `0.1`, not `0.10000000000000001`.

#include <cstdint>
#include <optional>
#include <string>

#include <nlhinf/core/types.hpp>

namespace nlhinf::cli {

/// Shortest round-trip form of x (std::to_chars without a format or precision): the fewest
/// characters that std::from_chars (or strtod) turns back into exactly x. Infinities print as
/// `inf` / `-inf`, every NaN as `nan`.
[[nodiscard]] std::string format_number(double x);

/// An integer in decimal.
[[nodiscard]] std::string format_number(std::int64_t x);

/// A 3-vector as `[x, y, z]`, each number as format_number prints it.
[[nodiscard]] std::string format_vector(const Vector3<double>& v);

/// Appends the shortest round-trip form of x to `out` without a temporary string. As
/// format_number, except that −0 prints as `0`.
void append_number(std::string& out, double x);

/// The most characters write_number writes ("-2.2250738585072014e-308" is 24).
inline constexpr int max_number_chars = 32;

/// Writes append_number's text of x at `first` (room for max_number_chars) and returns the end:
/// for the `run` CSV, which prints a quarter of a million numbers into one buffer.
char* write_number(char* first, double x) noexcept;

/// format_number(*x), or the empty string (CSV: "not applicable") when x is empty.
[[nodiscard]] std::string format_optional(const std::optional<double>& x);

}  // namespace nlhinf::cli
