// compare_csv: compares a fresh `nlhinf run` CSV with its golden file, column by column.
// Plain C++17, no dependencies (it must keep working when everything else is being changed).
//
//   compare_csv [--rtol R] [--atol A] [--peak-rtol P] [--factor K] [--exact COLUMN]...
//               [--max-report N] [--verbose] GOLDEN FRESH
//
// Both files: one or more leading `#` metadata lines (contents ignored: version and paths change),
// one header, data rows. They match when the headers are identical, the row counts are equal, the
// --exact columns (default: t) are equal, and every other value b (golden) and a (fresh) satisfies
//   |a - b| <= atol_col + R |b|,  atol_col = A + P max_rows |b_col|
// with R, A, P each multiplied by K (default 1; the tests pass the integrator's own rtol, atol and
// a factor). Empty fields must be empty in both, non-finite values spelled the same, and each row
// must have the header's number of fields. The peak term is there because an integrator's error is
// set by the largest value a component has had, not by its current one (docs/dev/golden-files.md).
// On failure the first mismatches are printed. Exit: 0 match, 1 mismatch, 2 usage or unreadable file.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

namespace {

struct Options {
  double rtol = 0;
  double atol = 0;
  double peak_rtol = 0;
  double factor = 1;
  std::vector<std::string> exact;
  std::size_t max_report = 10;
  bool verbose = false;
  std::string golden, fresh;
};

struct Table {
  std::size_t metadata_lines = 0;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> row_lines;  // 1-based line number of each row, for the report
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::string::size_type start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

// Reads a CSV; false (with a message) if it cannot be read or has no header.
bool read_table(const std::string& path, Table& t, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "cannot read '" + path + "'";
    return false;
  }
  std::string line;
  std::size_t number = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty() && line[0] == '#') {
      if (!header_seen) ++t.metadata_lines;  // metadata is leading only (docs/cli.md)
      continue;
    }
    if (!header_seen) {
      t.header = split(line);
      header_seen = true;
      continue;
    }
    t.rows.push_back(split(line));
    t.row_lines.push_back(number);
  }
  if (!header_seen) {
    error = "'" + path + "' has no header line";
    return false;
  }
  return true;
}

// A whole field as a number; false for text that is not one (an empty field included).
bool parse(const std::string& s, double& x) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  x = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && (errno == 0 || errno == ERANGE);
}

// Shortest %g text that reads back as x (as the tool prints: 1e-06, not 9.9999999999999995e-07).
std::string num(double x) {
  char buf[40];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, x);
    if (std::strtod(buf, nullptr) == x || !std::isfinite(x)) break;
  }
  return buf;
}

struct Mismatch {
  std::size_t row;  // 0-based data row
  std::size_t col;
  std::string fresh, golden;
  double diff, tolerance;  // diff = NaN for a non-numeric mismatch
};

int usage(const char* why) {
  std::cerr << "compare_csv: " << why << "\n"
            << "usage: compare_csv [--rtol R] [--atol A] [--peak-rtol P] [--factor K] [--exact COLUMN]... "
               "[--max-report N] [--verbose] GOLDEN FRESH\n";
  return 2;
}

bool parse_option_value(const char* text, double& value) { return parse(text, value) && value >= 0; }

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--verbose") {
      o.verbose = true;
    } else if ((a == "--rtol" || a == "--atol" || a == "--peak-rtol" || a == "--factor") && has_value) {
      double& target = a == "--rtol" ? o.rtol : a == "--atol" ? o.atol : a == "--peak-rtol" ? o.peak_rtol : o.factor;
      if (!parse_option_value(argv[++i], target)) return usage(("bad value for " + a).c_str());
    } else if (a == "--exact" && has_value) {
      o.exact.emplace_back(argv[++i]);
    } else if (a == "--max-report" && has_value) {
      double n = 0;
      if (!parse_option_value(argv[++i], n)) return usage("bad value for --max-report");
      o.max_report = static_cast<std::size_t>(n);
    } else if (!a.empty() && a[0] == '-') {
      return usage(("unknown option or missing value: " + a).c_str());
    } else {
      positional.push_back(a);
    }
  }
  if (positional.size() != 2) return usage("expected GOLDEN and FRESH");
  o.golden = positional[0];
  o.fresh = positional[1];
  if (o.exact.empty()) o.exact.emplace_back("t");
  o.rtol *= o.factor;
  o.atol *= o.factor;
  o.peak_rtol *= o.factor;

  Table golden, fresh;
  std::string error;
  if (!read_table(o.golden, golden, error) || !read_table(o.fresh, fresh, error)) {
    std::cerr << "compare_csv: " << error << "\n";
    return 2;
  }
  const std::string what = "compare_csv: '" + o.fresh + "' vs golden '" + o.golden + "': ";

  // Shape first: when it differs, value-by-value comparison would only add noise.
  std::vector<std::string> shape;
  if (golden.metadata_lines == 0) shape.push_back("the golden file has no leading # metadata lines");
  if (fresh.metadata_lines == 0) shape.push_back("the fresh file has no leading # metadata lines");
  if (golden.header != fresh.header) {
    std::string text = "headers differ:\n    golden: ";
    for (std::size_t j = 0; j < golden.header.size(); ++j) text += (j ? "," : "") + golden.header[j];
    text += "\n    fresh:  ";
    for (std::size_t j = 0; j < fresh.header.size(); ++j) text += (j ? "," : "") + fresh.header[j];
    shape.push_back(text);
  }
  if (golden.rows.size() != fresh.rows.size())
    shape.push_back(std::to_string(fresh.rows.size()) + " data rows, the golden file has " +
                    std::to_string(golden.rows.size()));
  const Table* tables[] = {&golden, &fresh};
  for (const Table* t : tables) {
    for (std::size_t i = 0; i < t->rows.size(); ++i) {
      if (t->rows[i].size() != t->header.size()) {
        shape.push_back(std::string(t == &golden ? "golden" : "fresh") + " line " + std::to_string(t->row_lines[i]) +
                        " has " + std::to_string(t->rows[i].size()) + " fields, the header " +
                        std::to_string(t->header.size()));
        break;
      }
    }
  }
  std::vector<bool> exact(golden.header.size(), false);
  for (const std::string& name : o.exact) {
    const auto it = std::find(golden.header.begin(), golden.header.end(), name);
    if (it == golden.header.end())
      shape.push_back("no column '" + name + "' (--exact)");
    else
      exact[static_cast<std::size_t>(it - golden.header.begin())] = true;
  }
  if (!shape.empty()) {
    std::cout << what << "the files differ in shape:\n";
    for (const std::string& s : shape) std::cout << "  - " << s << "\n";
    return 1;
  }

  // Each column's peak |golden value| sets its absolute tolerance.
  const std::size_t ncol = golden.header.size();
  std::vector<double> atol_col(ncol, o.atol);
  for (std::size_t j = 0; j < ncol; ++j) {
    double peak = 0;
    for (const auto& row : golden.rows) {
      double x = 0;
      if (parse(row[j], x) && std::isfinite(x)) peak = std::max(peak, std::fabs(x));
    }
    atol_col[j] = o.atol + o.peak_rtol * peak;
  }

  std::vector<Mismatch> mismatches;
  std::size_t count = 0;
  std::vector<double> worst_ratio(ncol, 0), worst_diff(ncol, 0);
  std::vector<std::size_t> worst_row(ncol, 0);
  for (std::size_t i = 0; i < golden.rows.size(); ++i) {
    for (std::size_t j = 0; j < ncol; ++j) {
      const std::string& gs = golden.rows[i][j];
      const std::string& fs = fresh.rows[i][j];
      if (gs == fs) continue;
      double b = 0, a = 0;
      const bool numbers = parse(gs, b) && parse(fs, a) && std::isfinite(a) && std::isfinite(b);
      double diff = std::numeric_limits<double>::quiet_NaN();
      double tol = 0;
      bool bad = true;
      if (numbers) {
        diff = std::fabs(a - b);
        tol = exact[j] ? 0 : atol_col[j] + o.rtol * std::fabs(b);
        bad = !(diff <= tol);
        const double ratio = diff == 0 ? 0 : tol > 0 ? diff / tol : std::numeric_limits<double>::infinity();
        if (ratio > worst_ratio[j]) {
          worst_ratio[j] = ratio;
          worst_row[j] = i;
        }
        worst_diff[j] = std::max(worst_diff[j], diff);
      } else {
        worst_ratio[j] = std::numeric_limits<double>::infinity();
        worst_row[j] = i;
      }
      if (bad) {
        ++count;
        if (mismatches.size() < o.max_report) mismatches.push_back({i, j, fs, gs, diff, tol});
      }
    }
  }

  const auto row_label = [&](std::size_t i) {
    return "row " + std::to_string(i + 1) + " (line " + std::to_string(fresh.row_lines[i]) + ", " + golden.header[0] +
           " = " + golden.rows[i][0] + ")";
  };
  // Per column: its absolute tolerance and how close it came (all columns with --verbose, else
  // on failure the failing ones), to see the margin and which quantity moved.
  const auto column_summary = [&](bool failing_only) {
    std::cout << "  per column: atol_col, largest |diff|, largest |diff| / tolerance (where)\n";
    for (std::size_t j = 0; j < ncol; ++j) {
      if (failing_only && !(worst_ratio[j] > 1)) continue;
      std::cout << "    " << golden.header[j] << ": " << (exact[j] ? "exact" : num(atol_col[j])) << ", "
                << num(worst_diff[j]) << ", " << num(worst_ratio[j])
                << (worst_ratio[j] > 0 ? " (" + row_label(worst_row[j]) + ")" : std::string()) << "\n";
    }
  };
  const std::size_t values = golden.rows.size() * ncol;
  if (count == 0) {
    std::size_t jw = 0;
    for (std::size_t j = 1; j < ncol; ++j)
      if (worst_ratio[j] > worst_ratio[jw]) jw = j;
    std::cout << what << "match: " << golden.rows.size() << " rows x " << ncol
              << " columns; largest |diff| / tolerance = " << num(worst_ratio[jw])
              << (worst_ratio[jw] > 0 ? " (column " + golden.header[jw] + ", " + row_label(worst_row[jw]) + ")" : "")
              << "\n";
    if (o.verbose) column_summary(false);
    return 0;
  }
  std::cout << what << count << " of " << values
            << " values differ beyond |fresh - golden| <= atol_col + rtol |golden| (rtol = " << num(o.rtol)
            << ", atol = " << num(o.atol) << ", peak_rtol = " << num(o.peak_rtol) << "); the first "
            << mismatches.size() << ":\n";
  for (const Mismatch& m : mismatches) {
    std::cout << "  " << row_label(m.row) << ", column " << golden.header[m.col] << ": fresh = '" << m.fresh
              << "', golden = '" << m.golden << "'";
    if (std::isnan(m.diff))
      std::cout << " (not comparable as numbers)\n";
    else
      std::cout << ", |diff| = " << num(m.diff) << " > tolerance " << num(m.tolerance)
                << (exact[m.col] ? " (exact column)" : "") << "\n";
  }
  column_summary(!o.verbose);
  return 1;
}
