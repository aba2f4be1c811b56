#include "cli/csv.hpp"

#include <stdexcept>
#include <utility>

#include <nlhinf/version.hpp>

namespace nlhinf::cli {

CsvTable::CsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {}

void CsvTable::add_comment(std::string_view text) {
  std::string line(text);
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  comments_.push_back(std::move(line));
}

void CsvTable::add_row(std::vector<std::string> fields) {
  if (fields.size() != columns_.size())
    throw std::logic_error("CSV row has " + std::to_string(fields.size()) + " fields for " +
                           std::to_string(columns_.size()) + " columns");
  rows_.push_back(std::move(fields));
}

std::string CsvTable::str() const {
  std::string out;
  for (const std::string& c : comments_) out += "# " + c + '\n';
  const auto append_line = [&out](const std::vector<std::string>& fields) {
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (i != 0) out += ',';
      out += csv_field(fields[i]);
    }
    out += '\n';
  };
  append_line(columns_);
  for (const auto& row : rows_) append_line(row);
  return out;
}

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

std::string units_text(UnitSystem units) {
  const UnitSymbols u = symbols(units);
  return std::string(u.system) + " (" + u.mass + ", " + u.length + ", s, " + u.force + ", angles in rad)";
}

void add_standard_metadata(CsvTable& table, std::string_view scenario_path, const std::vector<std::string>& overrides,
                           UnitSystem units) {
  table.add_comment("nlhinf " NLHINF_VERSION_STRING);
  table.add_comment("scenario: " + std::string(scenario_path));
  for (const std::string& o : overrides) table.add_comment("set: " + o);
  table.add_comment("units: " + units_text(units));
}

}  // namespace nlhinf::cli
