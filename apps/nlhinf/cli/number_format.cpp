#include "cli/number_format.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <system_error>

namespace nlhinf::cli {

std::string format_number(double x) {
  // Normalize NaN: to_chars would print the sign bit ("-nan"), which says nothing useful.
  if (std::isnan(x)) return "nan";
  // 32 characters hold the longest shortest form, e.g. "-2.2250738585072014e-308" (24).
  std::array<char, 32> buffer{};
  const std::to_chars_result r = std::to_chars(buffer.data(), buffer.data() + buffer.size(), x);
  if (r.ec != std::errc()) return "nan";  // unreachable with 32 characters
  return std::string(buffer.data(), r.ptr);
}

char* write_number(char* first, double x) noexcept {
  if (std::isnan(x)) {
    first[0] = 'n';
    first[1] = 'a';
    first[2] = 'n';
    return first + 3;
  }
  if (x == 0) x = 0.0;                                           // -0 prints as 0
  return std::to_chars(first, first + max_number_chars, x).ptr;  // always fits (see the header)
}

void append_number(std::string& out, double x) {
  char buffer[max_number_chars];
  out.append(buffer, write_number(buffer, x));
}

std::string format_number(std::int64_t x) {
  std::array<char, 24> buffer{};
  const std::to_chars_result r = std::to_chars(buffer.data(), buffer.data() + buffer.size(), x);
  return std::string(buffer.data(), r.ptr);
}

std::string format_optional(const std::optional<double>& x) { return x ? format_number(*x) : std::string(); }

std::string format_vector(const Vector3<double>& v) {
  return "[" + format_number(v(0)) + ", " + format_number(v(1)) + ", " + format_number(v(2)) + "]";
}

}  // namespace nlhinf::cli
