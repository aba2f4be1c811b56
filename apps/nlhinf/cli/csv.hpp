#pragma once
/// @file
/// The CSV files of the tool (docs/cli.md): optional leading `#` metadata lines, one header row, data rows;
/// comma-separated, `\n` line ends, numbers in shortest round-trip form, empty field = not
/// applicable. Fields that hold a comma, a quote or a line break are quoted as in RFC 4180.

#include <string>
#include <string_view>
#include <vector>

#include <nlhinf/core/units.hpp>

namespace nlhinf::cli {

/// A CSV document held in memory (the commands build it whole, then write it atomically).
class CsvTable {
 public:
  /// A table with these column names (the header row).
  explicit CsvTable(std::vector<std::string> columns);

  /// Appends a `# text` metadata line (line breaks in text become spaces). Comments precede the header.
  void add_comment(std::string_view text);

  /// Appends a data row; throws std::logic_error unless it has one field per column.
  void add_row(std::vector<std::string> fields);

  [[nodiscard]] const std::vector<std::string>& columns() const noexcept { return columns_; }
  [[nodiscard]] const std::vector<std::vector<std::string>>& rows() const noexcept { return rows_; }

  /// The whole document.
  [[nodiscard]] std::string str() const;

 private:
  std::vector<std::string> comments_;
  std::vector<std::string> columns_;
  std::vector<std::vector<std::string>> rows_;
};

/// One field, quoted when it holds `,`, `"`, CR or LF (quotes doubled); otherwise unchanged.
[[nodiscard]] std::string csv_field(std::string_view text);

/// "imperial (slug, ft, s, lbf, angles in rad)": the unit system of every dimensional column.
[[nodiscard]] std::string units_text(UnitSystem units);

/// The standard metadata lines of every nlhinf CSV: `# nlhinf X.Y.Z`, `# scenario: PATH`,
/// `# set: KEY=VALUE` for each command-line override, in order, and `# units: …`.
void add_standard_metadata(CsvTable& table, std::string_view scenario_path, const std::vector<std::string>& overrides,
                           UnitSystem units);

}  // namespace nlhinf::cli
