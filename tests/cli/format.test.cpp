// Numbers and CSV as docs/cli.md fixes them: shortest round-trip numbers, RFC 4180 fields,
// metadata lines before the header.
#include <catch2/catch.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

#include "cli/csv.hpp"
#include "cli/number_format.hpp"

using nlhinf::cli::csv_field;
using nlhinf::cli::CsvTable;
using nlhinf::cli::format_number;
using nlhinf::cli::format_optional;

TEST_CASE("format_number: 0.1 prints as 0.1, not 0.10000000000000001 (shortest round trip)") {
  CHECK(format_number(0.1) == "0.1");
  CHECK(format_number(2.0) == "2");
  CHECK(format_number(-11.78) == "-11.78");
  CHECK(format_number(0.0356) == "0.0356");
  CHECK(format_number(1e-300) == "1e-300");
  CHECK(format_number(0.1 + 0.2) == "0.30000000000000004");  // the shortest text of that double
}

TEST_CASE("format_number: every printed double reads back exactly") {
  // Independent evidence: std::from_chars is the inverse the contract promises readers.
  std::mt19937_64 random(20000);  // fixed seed: the sample is the same on every run
  for (int i = 0; i < 20000; ++i) {
    std::uint64_t bits = random();
    double x = 0;
    std::memcpy(&x, &bits, sizeof x);
    if (!std::isfinite(x)) continue;
    const std::string text = format_number(x);
    double back = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), back);
    REQUIRE(r.ec == std::errc());
    REQUIRE(r.ptr == text.data() + text.size());
    REQUIRE(std::memcmp(&back, &x, sizeof x) == 0);
  }
}

TEST_CASE("format_number: infinities print as inf and -inf, every NaN as nan") {
  CHECK(format_number(std::numeric_limits<double>::infinity()) == "inf");
  CHECK(format_number(-std::numeric_limits<double>::infinity()) == "-inf");
  CHECK(format_number(std::numeric_limits<double>::quiet_NaN()) == "nan");
  CHECK(format_number(-std::numeric_limits<double>::quiet_NaN()) == "nan");
  CHECK(format_number(std::int64_t{-42}) == "-42");
  CHECK(format_optional(std::nullopt).empty());  // empty field = not applicable
  CHECK(format_optional(0.5) == "0.5");
}

TEST_CASE("CSV: fields holding a comma, quote or line break are quoted (RFC 4180)") {
  CHECK(csv_field("plain") == "plain");
  CHECK(csv_field("") == "");
  CHECK(csv_field("a,b") == "\"a,b\"");
  CHECK(csv_field("say \"hi\"") == "\"say \"\"hi\"\"\"");
  CHECK(csv_field("two\nlines") == "\"two\nlines\"");
}

TEST_CASE("CSV: metadata lines precede the one header row, rows follow in order") {
  CsvTable t({"a", "b"});
  t.add_row({"1", ""});
  t.add_comment("nlhinf test\nwith a line break");
  t.add_row({"x,y", "2"});
  CHECK(t.str() == "# nlhinf test with a line break\na,b\n1,\n\"x,y\",2\n");
}

TEST_CASE("CSV: a row with the wrong number of fields is a programming error") {
  CsvTable t({"a", "b"});
  CHECK_THROWS_AS(t.add_row({"1"}), std::logic_error);
}
