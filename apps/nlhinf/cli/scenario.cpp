// Scenario loading: the only translation unit that includes toml++.
//
// Three layers of keys are merged, later ones replacing earlier ones key by key:
//   1. the vehicle file's [vehicle] table (when vehicle.file is given),
//   2. the scenario file,
//   3. the --set KEY=VALUE overrides.
// Each TOML file is first "flattened" into a map from dotted key path to its node and position
// (unknown keys are reported there, with a suggestion); the merged map is then validated key by
// key and across keys. Every problem is collected and reported together.

#include "cli/scenario.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string_view>
#include <utility>

#include <toml++/toml.h>

#include <nlhinf/control/modes.hpp>
#include <nlhinf/gust/dryden.hpp>
#include <nlhinf/gust/gauss_markov.hpp>

#include "cli/number_format.hpp"
#include "cli/scenario_schema.hpp"
#include "cli/settings.hpp"

namespace nlhinf::cli {
namespace fs = std::filesystem;

Location Scenario::where(std::string_view key) const {
  const auto it = locations.find(key);
  if (it != locations.end()) return it->second;
  return Location{path, 1, 1};
}

Override parse_override(std::string_view text) {
  const auto eq = text.find('=');
  const auto trim = [](std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
  };
  if (eq == std::string_view::npos || trim(text.substr(0, eq)).empty())
    throw Error(ExitCode::usage,
                "--set expects KEY=VALUE, e.g. --set controller.gamma=2.5 (got '" + std::string(text) + "')");
  return Override(std::string(trim(text.substr(0, eq))), std::string(trim(text.substr(eq + 1))));
}

namespace {

// ---- positions and diagnostics -------------------------------------------------------------

Location location_of(const toml::source_region& r) {
  Location l;
  if (r.path) l.file = *r.path;
  l.line = r.begin.line;
  l.column = r.begin.column;
  return l;
}

/// User text quoted in a message, cut to a readable length (a generated file may hold a 1 MB key).
std::string clipped(std::string_view text) {
  constexpr std::size_t kShown = 60;
  if (text.size() <= kShown + 20) return std::string(text);
  return std::string(text.substr(0, kShown)) + "... (" + std::to_string(text.size()) + " characters)";
}

/// Collects problems; sorts them scenario file first (by position), then the vehicle file, then --set.
class Diagnostics {
 public:
  explicit Diagnostics(std::string scenario_file) : scenario_file_(std::move(scenario_file)) {}

  void add(Location where, std::string key, std::string message) {
    // A --set location already names the key: do not repeat it.
    if (where.line == 0 && where.file == "--set " + key) key.clear();
    key = clipped(key);
    if (where.line == 0) where.file = clipped(where.file);
    list_.push_back(Diagnostic{std::move(where), std::move(key), std::move(message)});
  }
  [[nodiscard]] bool empty() const noexcept { return list_.empty(); }

  [[nodiscard]] std::vector<Diagnostic> sorted() const {
    std::vector<Diagnostic> out = list_;
    const auto rank = [this](const Location& l) {
      if (l.file == scenario_file_) return 0;
      if (l.line == 0) return 2;  // --set
      return 1;                   // vehicle file
    };
    std::stable_sort(out.begin(), out.end(), [&](const Diagnostic& a, const Diagnostic& b) {
      const int ra = rank(a.where), rb = rank(b.where);
      if (ra != rb) return ra < rb;
      if (a.where.file != b.where.file) return a.where.file < b.where.file;
      if (a.where.line != b.where.line) return a.where.line < b.where.line;
      return a.where.column < b.where.column;
    });
    return out;
  }

 private:
  std::string scenario_file_;
  std::vector<Diagnostic> list_;
};

// ---- reading files -------------------------------------------------------------------------

/// Scenario and vehicle files are a few kB. The limit keeps a wrong path (a log, /dev/zero, a
/// generated 50 MB file) from exhausting memory or time: such a file is refused before parsing.
constexpr std::size_t kMaxInputBytes = std::size_t{16} << 20;

/// The whole file; Error(file_io) naming it (and `context`, e.g. "FILE:L:C: vehicle.file: ") when it
/// cannot be read or exceeds kMaxInputBytes.
std::string read_text_file(const fs::path& file, const std::string& what, const std::string& context) {
  const auto fail = [&](const std::string& reason) {
    throw Error(ExitCode::file_io, context + "cannot read " + what + " '" + file.string() + "': " + reason);
  };
  const auto too_large = [&](const std::string& size) {
    fail(size + ", larger than the " + std::to_string(kMaxInputBytes >> 20) +
         " MiB a scenario or vehicle file may have (is it the right file?)");
  };
  std::error_code ec;
  const fs::file_status st = fs::status(file, ec);  // follows symbolic links
  if (st.type() == fs::file_type::not_found) {
    // A symbolic link to nothing: say so, the bare "No such file" is confusing next to `ls`.
    std::error_code link_ec;
    if (fs::is_symlink(fs::symlink_status(file, link_ec)))
      fail("a symbolic link to '" + fs::read_symlink(file, link_ec).string() + "', which does not exist");
    fail(std::strerror(ENOENT));
  }
  if (ec) fail(ec.message());
  if (fs::is_directory(st)) fail("is a directory");
  if (fs::is_regular_file(st)) {
    const std::uintmax_t size = fs::file_size(file, ec);
    if (!ec && size > kMaxInputBytes) too_large(std::to_string(size) + " bytes");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(std::strerror(errno));
  // Read in blocks up to the limit: also bounds devices and pipes, whose size is not known.
  std::string text;
  char block[65536];
  while (in.read(block, sizeof block) || in.gcount() > 0) {
    text.append(block, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxInputBytes) too_large("more than " + std::to_string(kMaxInputBytes) + " bytes");
  }
  if (in.bad()) fail("read error");
  return text;
}

/// Parses TOML; malformed text is a ScenarioError at toml++'s position.
toml::table parse_toml(std::string_view text, const std::string& display_path) {
  try {
    return toml::parse(text, std::string_view(display_path));
  } catch (const toml::parse_error& e) {
    Location where = location_of(e.source());
    if (where.file.empty()) where.file = display_path;
    throw ScenarioError({Diagnostic{where, "", "invalid TOML: " + std::string(e.description())}});
  }
}

// ---- describing values ---------------------------------------------------------------------

std::string describe_node(const toml::node& n) {
  if (const auto* s = n.as_string()) {
    std::string text = s->get();
    if (text.size() > 40) text = text.substr(0, 37) + "...";
    return "string \"" + text + "\"";
  }
  if (const auto* i = n.as_integer()) return "integer " + std::to_string(i->get());
  if (const auto* f = n.as_floating_point()) return format_number(f->get());
  if (const auto* b = n.as_boolean()) return b->get() ? "boolean true" : "boolean false";
  if (const auto* a = n.as_array()) {
    if (a->empty()) return "an empty array";
    if (a->size() == 1) return "an array of 1 element";
    return "an array of " + std::to_string(a->size()) + " elements";
  }
  if (n.is_table()) return "a table";
  return "a date/time";
}

std::string mismatch(const KeySpec& spec, const toml::node& n) {
  return "expected " + describe_expected(spec) + " (got " + describe_node(n) + ")";
}

// ---- typed reading of one node (empty string = fine) ---------------------------------------

/// A finite number (integers accepted) within the spec's range.
std::string read_number(const toml::node& n, const KeySpec& spec, double& out) {
  double x = 0;
  if (const auto* i = n.as_integer()) {
    x = static_cast<double>(i->get());
  } else if (const auto* f = n.as_floating_point()) {
    x = f->get();
  } else {
    return mismatch(spec, n);
  }
  if (!std::isfinite(x) || !in_range(spec, x)) return mismatch(spec, n);
  out = x;
  return {};
}

std::string read_integer(const toml::node& n, const KeySpec& spec, std::int64_t& out) {
  const auto* i = n.as_integer();
  if (i == nullptr || !in_range(spec, static_cast<double>(i->get()))) return mismatch(spec, n);
  out = i->get();
  return {};
}

std::string read_string(const toml::node& n, const KeySpec& spec, std::string& out) {
  const auto* s = n.as_string();
  if (s == nullptr) return mismatch(spec, n);
  if (!is_choice(spec, s->get())) {
    const std::string hint = choice_hint(spec, s->get());
    return mismatch(spec, n) + (hint.empty() ? "" : "; " + hint);
  }
  out = s->get();
  return {};
}

std::string read_vector3(const toml::node& n, const KeySpec& spec, Vector3<double>& out) {
  const auto* a = n.as_array();
  if (a == nullptr || a->size() != 3) return mismatch(spec, n);
  for (std::size_t i = 0; i < 3; ++i) {
    const toml::node& e = *a->get(i);
    double x = 0;
    if (const auto* integer = e.as_integer()) {
      x = static_cast<double>(integer->get());
    } else if (const auto* f = e.as_floating_point()) {
      x = f->get();
    } else {
      return "expected " + describe_expected(spec) + " (got " + describe_node(e) + " as element " +
             std::to_string(i + 1) + ")";
    }
    if (!std::isfinite(x))
      return "expected an array of 3 finite numbers (got " + describe_node(e) + " as element " + std::to_string(i + 1) +
             ")";
    if (!in_range(spec, x))
      return "expected " + describe_expected(spec) + " (got " + describe_node(e) + " as element " +
             std::to_string(i + 1) + ")";
    out(static_cast<Eigen::Index>(i)) = x;
  }
  return {};
}

// ---- flattening a TOML document into key paths ---------------------------------------------

struct Entry {
  const toml::node* node = nullptr;
  Location key_at;    ///< where the key is written
  Location value_at;  ///< where its value starts
};

struct Layer {
  std::map<std::string, Entry, std::less<>> leaves;
  std::map<std::string, Location, std::less<>> tables;
  std::set<std::string, std::less<>> invalid;  ///< tables given as something else (already reported)
};

/// vehicle.inertia written as a 3x3 matrix: say how to write it, and whether it was symmetric.
std::string inertia_matrix_message(const KeySpec& spec, const toml::node& n) {
  const std::string expected = "expected a table { xx, yy, zz, xy, xz, yz }";
  const toml::array* rows = n.as_array();
  double m[3][3] = {};
  bool numeric = rows != nullptr && rows->size() == 3;
  for (std::size_t i = 0; numeric && i < 3; ++i) {
    const toml::array* row = rows->get(i)->as_array();
    numeric = row != nullptr && row->size() == 3;
    for (std::size_t j = 0; numeric && j < 3; ++j) {
      const toml::node& e = *row->get(j);
      numeric = e.is_number();
      if (numeric) m[i][j] = e.is_integer() ? static_cast<double>(e.as_integer()->get()) : e.as_floating_point()->get();
    }
  }
  if (!numeric) return mismatch(spec, n);
  // The components are given once each, so I_M is symmetric by construction; a matrix is not read.
  std::string asymmetric;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = i + 1; j < 3; ++j)
      if (m[i][j] != m[j][i])
        asymmetric += (asymmetric.empty() ? "" : ", ") + std::string("[") + std::to_string(i + 1) + "][" +
                      std::to_string(j + 1) + "] = " + format_number(m[i][j]) + " but [" + std::to_string(j + 1) +
                      "][" + std::to_string(i + 1) + "] = " + format_number(m[j][i]);
  if (!asymmetric.empty())
    return expected + " (got a 3x3 matrix that is not symmetric: " + asymmetric +
           "; an inertia matrix is symmetric, and each product of inertia is given once)";
  const auto product = [](double x) { return format_number(x == 0 ? 0.0 : -x); };
  return expected + " (got a 3x3 matrix; write it as inertia = { xx = " + format_number(m[0][0]) +
         ", yy = " + format_number(m[1][1]) + ", zz = " + format_number(m[2][2]) + ", xy = " + product(m[0][1]) +
         ", xz = " + product(m[0][2]) + ", yz = " + product(m[1][2]) + " }: the products enter I_M with a minus sign)";
}

/// Records every key of `table` under `prefix`; reports unknown keys (and, in a vehicle file,
/// keys that belong in the scenario).
void flatten(const toml::table& table, const std::string& prefix, bool vehicle_file, Layer& layer,
             Diagnostics& diagnostics) {
  for (auto&& [key, node] : table) {
    const std::string path = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    const Location key_at = location_of(key.source());
    const KeySpec* spec = find_key(path);
    if (spec == nullptr) {
      diagnostics.add(key_at, path, "unknown key (" + unknown_key_hint(path) + ")");
      continue;
    }
    if (vehicle_file && !spec->vehicle_file) {
      diagnostics.add(key_at, path,
                      path == "vehicle.file" ? "not allowed in a vehicle file (vehicle files do not include others)"
                                             : "not allowed in a vehicle file (it holds only a [vehicle] table "
                                               "with name, mass, inertia and span; put this key in the scenario)");
      continue;
    }
    if (spec->kind == ValueKind::table) {
      const toml::table* sub = node.as_table();
      if (sub == nullptr) {
        diagnostics.add(location_of(node.source()), path,
                        path == "vehicle.inertia" ? inertia_matrix_message(*spec, node) : mismatch(*spec, node));
        layer.invalid.insert(path);
        continue;
      }
      layer.tables.emplace(path, location_of(node.source()));
      flatten(*sub, path, vehicle_file, layer, diagnostics);
    } else {
      layer.leaves[path] = Entry{&node, key_at, location_of(node.source())};
    }
  }
}

// ---- the merged view the validation reads ----------------------------------------------------

class Reader {
 public:
  Reader(const Layer& merged, Location root, Diagnostics& diagnostics)
      : merged_(merged), root_(std::move(root)), diagnostics_(diagnostics) {}

  [[nodiscard]] bool present(std::string_view key) const {
    if (merged_.leaves.count(key) != 0 || merged_.tables.count(key) != 0) return true;
    // A table is present when any key under it is (e.g. only --set vehicle.inertia.xx=...).
    const std::string prefix = std::string(key) + ".";
    const auto it = merged_.leaves.lower_bound(prefix);
    return it != merged_.leaves.end() && it->first.compare(0, prefix.size(), prefix) == 0;
  }

  /// The key's value position, or that of the nearest enclosing table, or the file start.
  [[nodiscard]] Location where(std::string_view key) const {
    if (const auto it = merged_.leaves.find(key); it != merged_.leaves.end()) return it->second.value_at;
    std::string_view k = key;
    while (!k.empty()) {
      if (const auto it = merged_.tables.find(k); it != merged_.tables.end() && it->second.line != 0) return it->second;
      const auto dot = k.rfind('.');
      if (dot == std::string_view::npos) break;
      k = k.substr(0, dot);
    }
    return root_;
  }

  void problem(std::string_view key, std::string message) { problem_at(where(key), key, std::move(message)); }
  void problem_at(Location at, std::string_view key, std::string message) {
    diagnostics_.add(std::move(at), std::string(key), std::move(message));
  }
  [[nodiscard]] const Location& root() const noexcept { return root_; }

  /// Whether `key` or a table around it was given as something other than a table (reported
  /// once, where it was written: "missing" would repeat it).
  [[nodiscard]] bool invalid(std::string_view key) const {
    for (std::string_view k = key; !k.empty();) {
      if (merged_.invalid.count(k) != 0) return true;
      const auto dot = k.rfind('.');
      k = dot == std::string_view::npos ? std::string_view() : k.substr(0, dot);
    }
    return false;
  }

  void missing(std::string_view key, std::string_view why) {
    if (invalid(key)) return;
    const KeySpec* spec = find_key(key);
    std::string text = spec != nullptr && spec->kind == ValueKind::table ? "required table is missing (expected "
                                                                         : "required key is missing (expected ";
    text += why.empty() && spec != nullptr ? describe_expected(*spec) : std::string(why);
    problem(key, text + ")");
  }

  [[nodiscard]] const toml::node* node(std::string_view key) const {
    const auto it = merged_.leaves.find(key);
    return it == merged_.leaves.end() ? nullptr : it->second.node;
  }

  std::optional<double> number(std::string_view key) {
    return read<double>(key, [](const toml::node& n, const KeySpec& s, double& v) { return read_number(n, s, v); });
  }
  std::optional<std::int64_t> integer(std::string_view key) {
    return read<std::int64_t>(
        key, [](const toml::node& n, const KeySpec& s, std::int64_t& v) { return read_integer(n, s, v); });
  }
  std::optional<std::string> string(std::string_view key) {
    return read<std::string>(
        key, [](const toml::node& n, const KeySpec& s, std::string& v) { return read_string(n, s, v); });
  }
  /// Reads an array of 3 numbers into `out` (unchanged unless it returns true).
  bool vector3(std::string_view key, Vector3<double>& out) {
    const toml::node* n = node(key);
    if (n == nullptr) return false;
    Vector3<double> value = Vector3<double>::Zero();
    const std::string message = read_vector3(*n, *find_key(key), value);
    if (!message.empty()) {
      problem(key, message);
      return false;
    }
    out = value;
    return true;
  }

  /// The value of the key's string (cli/choices.hpp); empty when absent or not a choice (reported).
  template <class Enum>
  std::optional<Enum> choice(std::string_view key) {
    const std::optional<std::string> s = string(key);
    if (!s) return std::nullopt;
    return choice_named<Enum>(*s);
  }
  /// Whether the key is given but its value was refused (already reported): what depends on it is
  /// then not checked, so one wrong value gives one message.
  [[nodiscard]] bool refused(std::string_view key) const { return node(key) != nullptr && refused_.count(key) != 0; }

  /// Each element of an array key, checked by `check(element, index)`; empty when absent or bad.
  template <class F>
  bool for_each_element(std::string_view key, F check) {
    const toml::node* n = node(key);
    if (n == nullptr) return false;
    const KeySpec& spec = *find_key(key);
    const toml::array* a = n->as_array();
    if (a == nullptr || a->empty()) {
      problem(key, mismatch(spec, *n));
      return false;
    }
    bool ok = true;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      const std::string message = check(e);
      if (!message.empty()) {
        Location at = location_of(e.source());
        if (at.line == 0) at = where(key);  // a --set value: no positions
        diagnostics_.add(at, std::string(key), "element " + std::to_string(i + 1) + ": " + message);
        ok = false;
      }
    }
    return ok;
  }

 private:
  template <class T, class F>
  std::optional<T> read(std::string_view key, F reader) {
    const toml::node* n = node(key);
    if (n == nullptr) return std::nullopt;
    T value{};
    const std::string message = reader(*n, *find_key(key), value);
    if (!message.empty()) {
      problem(key, message);
      refused_.insert(std::string(key));
      return std::nullopt;
    }
    return value;
  }

  std::set<std::string, std::less<>> refused_;
  const Layer& merged_;
  Location root_;
  Diagnostics& diagnostics_;
};

// ---- the checks, section by section -----------------------------------------------------------

/// True when every value the caller needs was read.
template <class... T>
bool all(const std::optional<T>&... values) {
  return (values.has_value() && ...);
}

void validate_top(Reader& r, Scenario& s) {
  if (!r.present("schema")) {
    r.missing("schema", "schema = 1, the version of the scenario format this nlhinf reads");
  } else if (const auto v = r.integer("schema")) {
    if (*v != 1) r.problem("schema", "unsupported schema version (expected 1, got " + std::to_string(*v) + ")");
  }
  if (const auto u = r.choice<UnitSystem>("units")) s.units = *u;
}

/// Where to report a problem with I_M: the last layer that changed it (a --set override of a
/// component, else the scenario's own inertia, else the vehicle file's).
Location inertia_location(const Reader& r) {
  const Location table = r.where("vehicle.inertia");
  Location best = table;
  int best_rank = -1;
  for (const char* key : {"vehicle.inertia.xx", "vehicle.inertia.yy", "vehicle.inertia.zz", "vehicle.inertia.xy",
                          "vehicle.inertia.xz", "vehicle.inertia.yz"}) {
    if (r.node(key) == nullptr) continue;
    const Location at = r.where(key);
    const int rank = at.line == 0 ? 2 : at.file == r.root().file ? 1 : 0;
    if (rank > best_rank) {
      best_rank = rank;
      best = rank == 2 ? at : rank == 1 && table.file == at.file ? table : at;
    }
  }
  return best;
}

/// The components of the inertia table `table` (vehicle.inertia, plant.inertia): the moments are
/// required (`moment` says what is expected), the products 0 when absent (a vehicle with a plane of
/// symmetry has xy = yz = 0). Empty when one is missing or refused (reported).
std::optional<InertiaComponentsd> read_inertia(Reader& r, const std::string& table, const char* moment) {
  const auto component = [&](const char* leaf, bool required) -> std::optional<double> {
    const std::string key = table + "." + leaf;
    if (!r.present(key)) {
      if (required) r.missing(key, moment);
      return required ? std::nullopt : std::optional<double>(0.0);
    }
    return r.number(key);
  };
  const auto xx = component("xx", true), yy = component("yy", true), zz = component("zz", true),
             xy = component("xy", false), xz = component("xz", false), yz = component("yz", false);
  if (!all(xx, yy, zz, xy, xz, yz)) return std::nullopt;
  return InertiaComponentsd{*xx, *yy, *zz, *xy, *xz, *yz};
}

/// True when the model's m_s and I_M are valid (s.vehicle.body set).
bool validate_vehicle(Reader& r, Scenario& s) {
  if (!r.present("vehicle")) {
    r.missing("vehicle", "[vehicle] with mass and inertia, or file = \"PATH\" of a vehicle file");
    return false;
  }
  VehicleSpec& v = s.vehicle;
  (void)r.string("vehicle.file");  // type check only: the loader has already opened a valid one
  if (const auto name = r.string("vehicle.name")) v.name = *name;
  if (const auto span = r.number("vehicle.span")) v.span = *span;

  std::optional<double> mass;
  if (!r.present("vehicle.mass")) {
    r.missing("vehicle.mass", "a number > 0: the mass m_s (slug or kg)");
  } else {
    mass = r.number("vehicle.mass");
  }

  if (!r.present("vehicle.inertia")) {
    r.missing("vehicle.inertia", "inertia = { xx, yy, zz, xy, xz, yz } (slug*ft^2 or kg*m^2)");
    return false;
  }
  const std::optional<InertiaComponentsd> inertia = read_inertia(r, "vehicle.inertia", "a number: a moment of inertia");
  if (!all(mass, inertia)) return false;

  v.mass = *mass;
  v.inertia = *inertia;
  const auto body = MassPropertiesd::create(v.mass, v.inertia);  // ERRATA 9: products with a minus sign
  if (body.ok()) {
    v.body = body.value();
    return true;
  }
  const Vector3<double> values = detail::symmetric_eigenvalues(inertia_matrix(v.inertia));
  const std::string matrix =
      " (I_M = [[xx, -xy, -xz], [-xy, yy, -yz], [-xz, -yz, zz]] has eigenvalues " + format_vector(values);
  if (body.status() == Status::inertia_ill_conditioned) {
    r.problem_at(inertia_location(r), "vehicle.inertia",
                 std::string(describe(body.status())) + matrix + "; the smallest must exceed " +
                     format_number(MassPropertiesd::conditioning_limit() / std::numeric_limits<double>::epsilon()) +
                     " epsilon = " + format_number(MassPropertiesd::conditioning_limit()) + " times the largest)");
  } else {
    r.problem_at(inertia_location(r), "vehicle.inertia",
                 std::string(describe(body.status())) + matrix + "; all must be > 0)");
  }
  return false;
}

/// A [plant] channels key: one number for all six channels or six values (`out` unchanged unless
/// it returns true).
bool read_channels(Reader& r, std::string_view key, Vector6<double>& out) {
  const toml::node* n = r.node(key);
  if (n == nullptr) return false;
  const KeySpec& spec = *find_key(key);
  if (n->as_array() == nullptr) {
    const std::optional<double> x = r.number(key);
    if (!x) return false;
    out.setConstant(*x);
    return true;
  }
  const toml::array& a = *n->as_array();
  if (a.size() != 6) {
    r.problem(key, "expected " + describe_expected(spec) + " (got an array of " + std::to_string(a.size()) + ")");
    return false;
  }
  Vector6<double> v;
  for (std::size_t i = 0; i < 6; ++i) {
    const toml::node& e = *a.get(i);
    double x = 0;
    const std::string message = read_number(e, spec, x);
    if (!message.empty()) {
      Location at = location_of(e.source());
      if (at.line == 0) at = r.where(key);  // a --set value: no positions
      r.problem_at(at, key, "element " + std::to_string(i + 1) + ": " + message);
      return false;
    }
    v(static_cast<Eigen::Index>(i)) = x;
  }
  out = v;
  return true;
}

/// [plant] (core/plant.hpp): the true vehicle as the model scaled or given anew, its actuators and
/// its delay. Needs a valid [vehicle] (the model it departs from).
void validate_plant(Reader& r, Scenario& s, bool vehicle_ok) {
  PlantSpec& p = s.plant;
  p.plant = Plantd::of(s.vehicle.body);
  if (!r.present("plant")) return;
  p.given = true;
  const auto exclusive = [&](const char* a, const char* b) {
    if (r.present(a) && r.present(b))
      r.problem(b, std::string("give either plant.") + (a + 6) + " or plant." + (b + 6) + ", not both");
  };
  exclusive("plant.mass", "plant.mass_scale");
  exclusive("plant.inertia", "plant.inertia_scale");
  exclusive("plant.actuator_time_constant", "plant.actuator_natural_frequency");

  double mass = s.vehicle.mass;
  if (const auto m = r.number("plant.mass")) mass = *m;
  if (const auto k = r.number("plant.mass_scale")) mass = s.vehicle.mass * *k;
  InertiaComponentsd inertia = s.vehicle.inertia;
  if (const auto k = r.number("plant.inertia_scale")) {
    inertia = InertiaComponentsd{inertia.xx * *k, inertia.yy * *k, inertia.zz * *k,
                                 inertia.xy * *k, inertia.xz * *k, inertia.yz * *k};
  }
  bool inertia_ok = true;
  if (r.present("plant.inertia")) {  // a full I_M of the true vehicle, read as [vehicle]'s
    const std::optional<InertiaComponentsd> given =
        read_inertia(r, "plant.inertia", "a number: a moment of inertia of the true vehicle");
    inertia_ok = given.has_value();
    if (inertia_ok) inertia = *given;
  }
  if (inertia_ok && vehicle_ok) {
    const auto body = MassPropertiesd::create(mass, inertia);  // ERRATA 9: products with a minus sign
    if (body.ok()) {
      p.plant.body = body.value();
      p.model_error =
          !(body.value().mass() == s.vehicle.body.mass() && body.value().inertia() == s.vehicle.body.inertia());
    } else {
      const char* key = body.status() == Status::non_positive_mass ? "plant.mass"
                        : r.present("plant.inertia")               ? "plant.inertia"
                                                                   : "plant.inertia_scale";
      r.problem(key, std::string("the true vehicle's mass properties are refused: ") + describe(body.status()));
    }
  }

  Actuatorsd& a = p.plant.actuators;
  (void)read_channels(r, "plant.actuator_time_constant", a.time_constant);
  const bool frequency = read_channels(r, "plant.actuator_natural_frequency", a.natural_frequency);
  const bool damping = read_channels(r, "plant.actuator_damping", a.damping);
  if (r.present("plant.actuator_natural_frequency") != r.present("plant.actuator_damping")) {
    const char* given =
        r.present("plant.actuator_damping") ? "plant.actuator_damping" : "plant.actuator_natural_frequency";
    r.problem(given,
              "a second-order actuator needs both plant.actuator_natural_frequency (rad/s) and "
              "plant.actuator_damping");
  } else if (frequency != damping) {
    a.natural_frequency.setZero();  // one of the two was refused (reported): no half-second-order model
    a.damping.setZero();
  }
  if (read_channels(r, "plant.actuator_rate_limit", a.rate_limit)) {
    for (int j = 0; j < 6; ++j)
      if (a.rate_limit(j) == 0) a.rate_limit(j) = std::numeric_limits<double>::infinity();  // 0: no limit
    for (int j = 0; j < 6; ++j) {
      if (!a.rate_limited(j) || a.order(j) != ActuatorOrder::ideal) continue;
      r.problem("plant.actuator_rate_limit",
                std::string("channel ") + control_channel_name(j) +
                    " has no actuator to limit (an ideal channel applies its command at once): give "
                    "plant.actuator_time_constant or plant.actuator_natural_frequency for every rate-limited "
                    "channel");
      a.rate_limit.setConstant(std::numeric_limits<double>::infinity());
      break;
    }
  }
  if (const auto d = r.number("plant.delay")) p.plant.delay = *d;
}

/// [sensor]: biases and noise of what the law measures (core/plant.hpp, Sensors). Noise needs the
/// sampled-data controller: a noisy reading is taken at a sample instant.
void validate_sensor(Reader& r, Scenario& s) {
  if (!r.present("sensor")) return;
  Sensorsd& sensors = s.plant.plant.sensors;
  s.plant.sensors_given = true;
  const double rad = Constants<double>::radians_per_degree();
  (void)r.vector3("sensor.velocity_bias", sensors.velocity_bias);
  (void)r.vector3("sensor.rate_bias", sensors.rate_bias);
  if (r.vector3("sensor.attitude_bias_deg", sensors.attitude_bias)) sensors.attitude_bias *= rad;
  const bool sampled = s.controller.sample_rate.has_value();
  for (const char* key : {"sensor.velocity_noise", "sensor.rate_noise", "sensor.attitude_noise_deg"}) {
    Vector3<double> v = Vector3<double>::Zero();
    if (!r.vector3(key, v)) continue;
    if (!sampled && !v.isZero(0)) {
      r.problem(key,
                "sensor noise needs the sampled-data controller (controller.sample_rate): a noisy reading is "
                "taken at a sample instant; the continuous law takes the sensor biases only");
      continue;
    }
    if (std::string_view(key) == "sensor.velocity_noise") sensors.velocity_noise = v;
    if (std::string_view(key) == "sensor.rate_noise") sensors.rate_noise = v;
    if (std::string_view(key) == "sensor.attitude_noise_deg") sensors.attitude_noise = v * rad;
  }
  if (const auto seed = r.integer("sensor.seed")) sensors.seed = static_cast<std::uint64_t>(*seed);
}

void validate_trim(Reader& r, Scenario& s, bool& trim_ok) {
  trim_ok = false;
  if (!r.present("trim")) {
    r.missing("trim", "[trim] with velocity = [U0, V0, W0]");
    return;
  }
  // (Plain vectors with flags rather than optional<Vector3>: gcc 12 -O3 warns falsely about the latter.)
  bool velocity_ok = false;
  if (!r.present("trim.velocity")) {
    r.missing("trim.velocity", "an array of 3 numbers: the trim velocity [U0, V0, W0]");
  } else {
    velocity_ok = r.vector3("trim.velocity", s.trim.trim.velocity);
  }
  s.trim.trim.body_rate.setZero();
  const bool rate_ok = !r.present("trim.body_rate") || r.vector3("trim.body_rate", s.trim.trim.body_rate);
  const std::optional<double> reference = r.number("trim.reference_speed");
  const bool reference_bad = r.present("trim.reference_speed") && !reference;
  if (!velocity_ok || !rate_ok || reference_bad) return;

  const double u0 = s.trim.trim.velocity(0);
  if (reference) {
    s.trim.reference_speed = *reference;
    s.trim.reference_speed_given = true;
  } else if (validate_speed(u0) == Status::ok) {
    s.trim.reference_speed = u0;
  } else {
    r.problem("trim.reference_speed",
              "required when U0 = trim.velocity[0] is not a speed > 0 (expected a number > 0, the speed that "
              "normalizes the problem (Sec. VII.B), e.g. the rotor tip speed in hover; got U0 = " +
                  format_number(u0) + ")");
    return;
  }
  trim_ok = true;
}

/// The trim rule of the mode (Sec. III: validate(trim, ModeProperties::trim)), reported at the part
/// of the trim it refuses.
void check_mode_trim(Reader& r, const Scenario& s) {
  const Trim<double>& t = s.trim.trim;
  const char* mode = s.controller.mode.name();
  const TrimRequirement requirement = visit_mode(
      s.controller.mode, [](auto tag) { return ModeProperties<typename decltype(tag)::template type<double>>::trim; });
  if (validate(t, requirement) == Status::ok) return;
  const Trim<double> velocity_only{t.velocity, Vector3<double>::Zero()};
  const Trim<double> rate_only{Vector3<double>::Zero(), t.body_rate};
  const auto report = [&](const char* key, const char* symbol, const Trim<double>& part, const Vector3<double>& got) {
    const Status st = validate(part, requirement);
    if (st == Status::ok) return;
    const char* section = requirement == TrimRequirement::hover ? "III.C" : "III.B";
    r.problem(key, "controller.mode = \"" + std::string(mode) + "\" needs " + key + " = [0, 0, 0] (" + symbol +
                       " = 0, Sec. " + section + ") (got " + format_vector(got) + "): " + describe(st));
  };
  report("trim.velocity", "Sigma0", velocity_only, t.velocity);
  report("trim.body_rate", "Omega0", rate_only, t.body_rate);
}

void validate_controller(Reader& r, Scenario& s, bool trim_ok) {
  if (!r.present("controller")) {
    r.missing("controller", "[controller] with mode");
    return;
  }
  ControllerSpec& c = s.controller;
  std::optional<ModeId> mode;
  if (!r.present("controller.mode")) {
    r.missing("controller.mode", "");
  } else {
    mode = r.choice<ModeId>("controller.mode");
  }
  const std::optional<DesignMethod> design = r.choice<DesignMethod>("controller.design");
  if (design) c.design = *design;
  if (const auto g = r.choice<GainUnits>("controller.gains")) c.gains = *g;
  c.c_sigma = r.number("controller.c_sigma");
  c.c_omega = r.number("controller.c_omega");
  c.c_omega_eps = r.number("controller.c_omega_eps");
  c.margin = r.number("controller.margin");
  c.beta = r.number("controller.beta");
  c.energy = r.number("controller.energy");
  c.min_delay_margin = r.number("controller.min_delay_margin");
  c.max_crossover = r.number("controller.max_crossover");
  c.sample_rate = r.number("controller.sample_rate");
  c.force_limit_given = r.vector3("controller.limits.force", c.limits.force);
  c.moment_limit_given = r.vector3("controller.limits.moment", c.limits.moment);

  if (!mode) return;
  c.mode = *mode;
  const std::string mode_name = mode->name();
  const GainSet used = mode_info(*mode).gains;
  const bool has_gains = used.count() > 0;

  // Weights: γ and ρu have no sensible default (they define the problem); ρσ, ρω, ρη default to 1.
  const auto weight = [&](const char* key, bool required, double fallback) -> std::optional<double> {
    if (!r.present(key)) {
      if (required) r.missing(key, "a number > 0; mode " + mode_name + " needs it");
      return required ? std::nullopt : std::optional<double>(fallback);
    }
    return r.number(key);
  };
  const auto rho_u = weight("controller.rho_u", has_gains, c.weights.rho_u);
  // min_gamma designs γ: none is needed (a given one is replaced by the designed one); 2 ρu
  // stands in until then.
  const bool designs_gamma = design && *design == DesignMethod::min_gamma;
  const auto gamma = designs_gamma && !r.present("controller.gamma")
                         ? std::optional<double>(2 * rho_u.value_or(1.0))
                         : weight("controller.gamma", has_gains, c.weights.gamma);
  const auto rho_sigma = weight("controller.rho_sigma", false, 1.0);
  const auto rho_omega = weight("controller.rho_omega", false, 1.0);
  const auto rho_eta = weight("controller.rho_eta", false, 1.0);
  const bool weights_ok = all(gamma, rho_sigma, rho_omega, rho_eta, rho_u);
  if (weights_ok) c.weights = DesignWeightsd{*gamma, *rho_sigma, *rho_omega, *rho_eta, *rho_u};

  // The sampled-data controller (docs/embedding.md).
  if (!has_gains) {
    for (const char* key :
         {"controller.sample_rate", "controller.limits", "controller.min_delay_margin", "controller.max_crossover"})
      if (r.present(key))
        r.problem(key, "controller.mode = \"" + mode_name +
                           "\" has no control law to sample, saturate or limit (u = 0): remove " + std::string(key) +
                           " or choose a mode");
  } else if (r.present("controller.limits") && !r.present("controller.sample_rate")) {
    r.problem("controller.limits",
              "saturation limits belong to the sampled-data controller: give "
              "controller.sample_rate (Hz) too (the continuous law of the paper is unbounded)");
  }

  // The mode's own rules on the weights and the trim (validate_mode_inputs, through its create()).
  if (has_gains && weights_ok) {
    const Status st = validate(c.weights);
    if (st != Status::ok)
      r.problem("controller.gamma", std::string(describe(st)) + " (got gamma = " + format_number(*gamma) +
                                        ", rho_u = " + format_number(*rho_u) + ")");
  }
  if (trim_ok) check_mode_trim(r, s);

  if (!has_gains || (!design && r.refused("controller.design"))) return;  // one message for a wrong design
  if (c.design == DesignMethod::given) {
    const auto need = [&](int gain, const char* key, const std::optional<double>& value) {
      if (!used.uses(gain)) return;
      if (!r.present(key)) {
        r.missing(key, "a number > 0; mode " + mode_name + " with design = \"given\" uses it");
        return;
      }
      if (!value) return;
      ControlGains<double> g;
      (gain == 0 ? g.c_sigma : gain == 1 ? g.c_omega : g.c_omega_eps) = *value;
      GainSet only;
      (gain == 0 ? only.c_sigma : gain == 1 ? only.c_omega : only.c_omega_eps) = true;
      const Status st = validate(g, only);
      if (st != Status::ok)
        r.problem(key, "expected a number > 0 for mode " + mode_name + ": " + describe(st) +
                           " (Eqs. 25, 39, 47, 51) (got " + format_number(*value) + ")");
    };
    need(0, "controller.c_sigma", c.c_sigma);
    need(1, "controller.c_omega", c.c_omega);
    need(2, "controller.c_omega_eps", c.c_omega_eps);
  } else if (c.design == DesignMethod::bounds && !r.present("controller.margin")) {
    r.missing("controller.margin", "a number > 1; design = \"bounds\" sets each gain to margin x its analytic bound");
  } else if (c.design == DesignMethod::min_energy && !r.present("controller.beta")) {
    r.missing("controller.beta", "a number < 0; design = \"min_energy\" minimizes J subject to lambda_max(M) <= beta");
  } else if (c.design == DesignMethod::max_convergence && !r.present("controller.energy")) {
    r.missing("controller.energy", "a number > 0; design = \"max_convergence\" minimizes lambda_max(M) at J = energy");
  } else if (designs_weights(c.design) && !used.c_omega) {
    r.problem("controller.design", "design = \"" + std::string(name_of(c.design)) +
                                       "\" needs a mode with a moment loop: " + mode_name +
                                       " leaves the rate and attitude free, so its loop cannot meet an implementation "
                                       "limit (choose hover, velocity_attitude or velocity_body_rate)");
  } else if (designs_weights(c.design) && !r.present("controller.min_delay_margin") &&
             !r.present("controller.max_crossover") && !r.present("controller.sample_rate")) {
    r.problem("controller.design",
              "design = \"" + std::string(name_of(c.design)) +
                  "\" designs under implementation limits: give controller.min_delay_margin (s), "
                  "controller.max_crossover (rad/s) or controller.sample_rate (Hz) (without one the gains grow "
                  "without bound and " +
                  (c.design == DesignMethod::min_gamma ? "gamma only approaches rho_u" : "so does the weight scale") +
                  ")");
  }
}

void validate_initial(Reader& r, Scenario& s) {
  (void)r.vector3("initial.velocity_error", s.initial.velocity_error);
  (void)r.vector3("initial.rate_error", s.initial.rate_error);
  (void)r.vector3("initial.attitude_deg", s.initial.attitude_deg);
}

void validate_gust(Reader& r, Scenario& s, bool trim_ok) {
  GustSpec& g = s.gust;
  const std::optional<GustModel> model = r.choice<GustModel>("gust.model");
  if (model) g.model = *model;
  g.scale_length = r.number("gust.scale_length");
  g.intensity = r.number("gust.intensity");
  g.sample_time = r.number("gust.sample_time");
  g.seed = r.integer("gust.seed");
  g.force_intensity_given = r.vector3("gust.force_intensity", g.force_intensity);
  g.moment_intensity_given = r.vector3("gust.moment_intensity", g.moment_intensity);
  g.correlation_time = r.number("gust.correlation_time");
  if (!model) return;

  if (*model == GustModel::dryden) {
    // Fig. 2: the filters need the span b, L_w and the airspeed V_t = |Sigma0|.
    if (!r.present("vehicle.span"))
      r.missing("vehicle.span",
                "a number > 0: the wing span b (ft or m) the Dryden gust filters of Fig. 2 need "
                "(gust.model = \"dryden\")");
    if (!r.present("gust.scale_length"))
      r.missing("gust.scale_length", "a number > 0: the turbulence scale length L_w (ft or m) of the Dryden filters");
    // The filters' own rule on the airspeed (DrydenFilter::create: non_positive_speed at hover).
    if (trim_ok && validate_speed(s.trim.trim.velocity.norm()) != Status::ok)
      r.problem("gust.model",
                "the Dryden gust model is undefined at hover: its filters need the airspeed "
                "V_t = |trim.velocity| > 0 (got |Sigma0| = 0; ERRATA 13); use gust.model = "
                "\"gauss_markov\" (body-axis force and moment disturbances) there");
  } else if (*model == GustModel::gauss_markov) {
    if (!r.present("gust.force_intensity"))
      r.missing("gust.force_intensity",
                "an array of 3 numbers >= 0: the rms disturbance force [d_x, d_y, d_z] "
                "(lbf or N) of gust.model = \"gauss_markov\"");
    if (!r.present("gust.moment_intensity"))
      r.missing("gust.moment_intensity",
                "an array of 3 numbers >= 0: the rms disturbance moment [d_l, d_m, d_n] "
                "(ft*lbf or N*m) of gust.model = \"gauss_markov\"");
    if (!r.present("gust.correlation_time"))
      r.missing("gust.correlation_time", "a number > 0: the correlation time (s) of the gauss_markov disturbances");
  }
}

/// Three significant digits, for a count that is only quoted ("1e+300 noise holds").
std::string approximately(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", x);
  return buffer;
}

void validate_simulation(Reader& r, Scenario& s) {
  SimulationSpec& sim = s.simulation;
  sim.duration = r.number("simulation.duration");
  sim.output_step = r.number("simulation.output_step");
  sim.rtol = r.number("simulation.rtol");
  sim.atol = r.number("simulation.atol");
  sim.method = r.choice<sim::Method>("simulation.method");
  sim.substeps = r.integer("simulation.substeps");
  sim.max_step = r.number("simulation.max_step");
  sim.max_steps = r.integer("simulation.max_steps");
  sim.initial_step = r.number("simulation.initial_step");
  if (s.controller.sample_rate && sim.method && !sim::integrates_sampled_loops(*sim.method))
    r.problem("simulation.method",
              std::string(sim::name_of(*sim.method)) +
                  " linearizes the continuous law about the trim and cannot integrate "
                  "the sampled-data controller (controller.sample_rate): use rk4_hold, adams or bdf");
  if (!sim.duration) return;

  // The time grids with the defaults `run` applies (resolve_settings), checked by the rules of
  // sim::validate; past max_grid_points the grids are not exact, and long before that the run
  // could not finish or hold its CSV.
  const RunSettings settings = resolve_settings(s);
  const sim::SimulationOptions& o = settings.options;
  if (r.present("simulation.output_step") && !sim.output_step) return;  // already reported
  if (o.output_step > o.duration) {
    r.problem("simulation.output_step", "must not exceed simulation.duration = " + format_number(o.duration) +
                                            " (got " + format_number(o.output_step) + ")");
    return;
  }
  const auto check_grid = [&](const char* step_key, bool step_given, double dt, const char* what) {
    const double points = o.duration / dt;
    if (sim::is_valid_grid(points)) return;
    // Blame the less usual of the two values (typical: 60 s, 0.01 s).
    const bool step_to_blame = step_given && 0.01 / dt > o.duration / 60;
    r.problem(step_to_blame ? step_key : "simulation.duration",
              "simulation.duration / " + std::string(step_key) + " = " + format_number(o.duration) + " s / " +
                  format_number(dt) + " s is " + approximately(points) + " " + what + "; at most " +
                  format_number(sim::max_grid_points) + " are supported");
  };
  check_grid("simulation.output_step", sim.output_step.has_value(), o.output_step, "output rows");
  if (const std::optional<double>& rate = s.controller.sample_rate) {
    const double samples = o.duration * *rate;
    if (!sim::is_valid_grid(samples))
      r.problem("controller.sample_rate",
                "simulation.duration x controller.sample_rate = " + format_number(o.duration) + " s x " +
                    format_number(*rate) + " Hz is " + approximately(samples) + " controller samples; at most " +
                    format_number(sim::max_grid_points) + " are supported");
  }
  if (s.gust.model != GustModel::none && !(r.present("gust.sample_time") && !s.gust.sample_time))
    check_grid("gust.sample_time", s.gust.sample_time.has_value(), o.hold, "noise holds");
}

/// Reads sweep.random: each key a sweepable number key that cannot change the design, each value
/// { normal = [mean, sd >= 0] } or { uniform = [low, high >= low] }. False when refused (reported).
bool read_random(Reader& r, SweepSpec& sweep) {
  const toml::node* n = r.node("sweep.random");
  if (n == nullptr) return false;
  const toml::table* table = n->as_table();
  if (table == nullptr || table->empty()) {
    r.problem("sweep.random", mismatch(*find_key("sweep.random"), *n));
    return false;
  }
  bool ok = true;
  for (auto&& [name, value] : *table) {
    const std::string key(name.str());
    const std::string path = "sweep.random.\"" + key + "\"";
    Location at = location_of(name.source());
    if (at.line == 0) at = r.where("sweep.random");
    const auto refuse = [&](const std::string& where, std::string message) {
      r.problem_at(at, where, std::move(message));
      ok = false;
    };
    const KeySpec* spec = find_key(key);
    if (spec == nullptr) {
      refuse(path, "unknown key \"" + clipped(key) + "\" (" + unknown_key_hint(key, true, true) + ")");
      continue;
    }
    if (!spec->sweepable || (spec->kind != ValueKind::number && spec->kind != ValueKind::channels)) {
      refuse(path, "expected the path of a number key that can be swept (got \"" + key + "\", which is " +
                       describe_expected(*spec) + ")");
      continue;
    }
    if (key.rfind("plant.", 0) != 0 && key.rfind("gust.", 0) != 0 && key.rfind("initial.", 0) != 0) {
      refuse(path,
             "expected a plant., gust. or initial. key (a random draw must not change the design, which is "
             "computed once for every sample)");
      continue;
    }
    const toml::table* d = value.as_table();
    const char* const expected = "expected { normal = [mean, sd] } or { uniform = [low, high] }";
    if (d == nullptr || d->size() != 1 || (d->get("normal") == nullptr && d->get("uniform") == nullptr)) {
      refuse(path, std::string(expected) + " (got " + describe_node(value) + ")");
      continue;
    }
    const bool normal = d->get("normal") != nullptr;
    const std::string dist_path = path + (normal ? ".normal" : ".uniform");
    const toml::array* pair = d->get(normal ? "normal" : "uniform")->as_array();
    double p[2] = {0, 0};
    bool numbers = pair != nullptr && pair->size() == 2;
    for (std::size_t i = 0; numbers && i < 2; ++i) {
      const toml::node& e = *pair->get(i);
      numbers = e.is_number();
      if (numbers) p[i] = e.is_integer() ? static_cast<double>(e.as_integer()->get()) : e.as_floating_point()->get();
      numbers = numbers && std::isfinite(p[i]);
    }
    if (!numbers) {
      refuse(dist_path, std::string("expected an array of 2 finite numbers: ") +
                            (normal ? "[mean, standard deviation]" : "[low, high]"));
      continue;
    }
    if (normal && p[1] < 0) {
      refuse(dist_path, "expected a standard deviation >= 0 (got " + format_number(p[1]) + ")");
      continue;
    }
    if (!normal && p[1] < p[0]) {
      refuse(dist_path, "expected low <= high (got [" + format_number(p[0]) + ", " + format_number(p[1]) + "])");
      continue;
    }
    RandomKey k;
    k.key = key;
    k.distribution = normal ? RandomKey::Distribution::normal : RandomKey::Distribution::uniform;
    k.a = p[0];
    k.b = p[1];
    k.where = at;
    sweep.random.push_back(std::move(k));
  }
  std::sort(sweep.random.begin(), sweep.random.end(),
            [](const RandomKey& x, const RandomKey& y) { return x.key < y.key; });
  return ok;
}

void validate_sweep(Reader& r, Scenario& s) {
  if (!r.present("sweep")) return;
  SweepSpec sweep;
  bool ok = true;

  // A Monte Carlo sweep: sweep.random and sweep.samples (the grid of parameter/values optional).
  const bool random = r.present("sweep.random");
  if (random) {
    ok = read_random(r, sweep) && ok;
    if (!r.present("sweep.samples")) {
      r.missing("sweep.samples", "an integer >= 1: the number of samples drawn from sweep.random");
      ok = false;
    } else if (const auto n = r.integer("sweep.samples")) {
      sweep.samples = *n;
    } else {
      ok = false;
    }
    if (r.present("sweep.random_seed")) {
      if (const auto seed = r.integer("sweep.random_seed")) {
        sweep.random_seed = static_cast<std::uint64_t>(*seed);
      } else {
        ok = false;
      }
    }
  } else {
    for (const char* key : {"sweep.samples", "sweep.random_seed"})
      if (r.present(key)) {
        r.problem(key, "needs sweep.random (the distributions to draw from)");
        ok = false;
      }
  }
  const bool grid = !random || r.present("sweep.parameter") || r.present("sweep.values");

  const KeySpec* swept = nullptr;
  if (!grid) {
    // no grid: every point is one sample
  } else if (!r.present("sweep.parameter")) {
    r.missing("sweep.parameter", "the path of the scalar key to sweep, e.g. \"gust.scale_length\"");
    ok = false;
  } else if (const auto p = r.string("sweep.parameter")) {
    swept = find_key(*p);
    if (swept == nullptr) {
      r.problem("sweep.parameter", "expected the path of a scalar scenario key (got unknown key \"" + clipped(*p) +
                                       "\"; " + unknown_key_hint(*p, true, true) + ")");
    } else if (!swept->sweepable) {
      r.problem("sweep.parameter", "expected the path of a scalar key that can be swept (got \"" + *p +
                                       "\", which is " + describe_expected(*swept) + ")");
      swept = nullptr;
    } else {
      sweep.parameter = *p;
    }
    ok = ok && swept != nullptr;
  } else {
    ok = false;
  }

  const toml::node* values = r.node("sweep.values");
  const toml::array* value_array = values != nullptr ? values->as_array() : nullptr;
  if (!grid) {
    // no grid
  } else if (!r.present("sweep.values")) {
    r.missing("sweep.values", "a non-empty array of values for the key sweep.parameter names");
    ok = false;
  } else if (values != nullptr && (value_array == nullptr || value_array->empty())) {
    // Checked even when sweep.parameter is wrong: it is a problem of its own.
    r.problem("sweep.values", mismatch(*find_key("sweep.values"), *values));
    ok = false;
  } else if (swept != nullptr) {
    const KeySpec& spec = *swept;
    ok = r.for_each_element("sweep.values", [&](const toml::node& e) -> std::string {
      std::string message;
      if (spec.kind == ValueKind::number || spec.kind == ValueKind::channels) {  // a channels key: one for all six
        double x = 0;
        message = read_number(e, spec, x);
        if (message.empty()) sweep.values.emplace_back(x);
      } else if (spec.kind == ValueKind::integer) {
        std::int64_t x = 0;
        message = read_integer(e, spec, x);
        if (message.empty()) sweep.values.emplace_back(x);
      } else {
        std::string x;
        message = read_string(e, spec, x);
        if (message.empty()) sweep.values.emplace_back(x);
      }
      if (message.empty()) {
        Location at = location_of(e.source());
        if (at.line == 0) at = r.where("sweep.values");  // a --set value: no positions
        sweep.value_locations.push_back(at);
      }
      return message.empty() ? message : message + ", as " + std::string(spec.path) + " takes";
    }) && ok;
  }

  if (r.present("sweep.seeds")) {
    ok = r.for_each_element("sweep.seeds", [&](const toml::node& e) -> std::string {
      const auto* i = e.as_integer();
      if (i == nullptr || !in_range(*find_key("sweep.seeds"), double(i->get())))
        return "expected an integer >= 0 (got " + describe_node(e) + ")";
      sweep.seeds.push_back(i->get());
      return {};
    }) && ok;
  }
  if (r.present("sweep.designs")) {
    const KeySpec& spec = *find_key("sweep.designs");
    ok = r.for_each_element("sweep.designs", [&](const toml::node& e) -> std::string {
      const auto* str = e.as_string();
      const std::optional<DesignMethod> d = str != nullptr ? choice_named<DesignMethod>(str->get()) : std::nullopt;
      if (!d) {
        const std::string hint = str != nullptr ? choice_hint(spec, str->get()) : std::string();
        return "expected one of the design methods (got " + describe_node(e) + ")" + (hint.empty() ? "" : "; " + hint);
      }
      sweep.designs.push_back(*d);
      return {};
    }) && ok;
  }
  for (const RandomKey& k : sweep.random)
    if (k.key == sweep.parameter) {
      r.problem_at(k.where, "sweep.random.\"" + k.key + "\"",
                   "is also sweep.parameter (a key is swept over its values or drawn, not both)");
      ok = false;
    }
  if (ok) s.sweep = std::move(sweep);
}

// ---- the normalized problem ------------------------------------------------------------------

/// The input key most likely to blame when the scales of Sec. VII.B are not representable
/// (Normalization::create: scale_not_representable): the one furthest from 1 in magnitude.
/// Without the check, m_s = 1e-308 passes every range check and then trips the core's asserts
/// (r_g overflows), and m_s = 1e308 makes the physical gains infinite.
std::string unrepresentable_scale_key(const Scenario& s) {
  const double mass = std::abs(std::log10(s.vehicle.mass));
  const double inertia = std::abs(std::log10(s.vehicle.body.inertia_norm()));
  const double speed = std::abs(std::log10(s.trim.reference_speed));
  if (speed >= mass && speed >= inertia) return s.trim.reference_speed_given ? "trim.reference_speed" : "trim.velocity";
  return mass >= inertia ? "vehicle.mass" : "vehicle.inertia";
}

// ---- --set ---------------------------------------------------------------------------------

/// Parses each override as the TOML document "v = VALUE" and records it under its key.
void add_overrides(const std::vector<Override>& overrides, std::vector<toml::table>& documents, Layer& layer,
                   Diagnostics& diagnostics) {
  documents.reserve(overrides.size());
  for (const Override& o : overrides) {
    const Location at = o.origin ? *o.origin : Location{"--set " + o.key, 0, 0};
    const KeySpec* spec = find_key(o.key);
    if (spec == nullptr) {
      diagnostics.add(at, o.key, "unknown key (" + unknown_key_hint(o.key, true) + ")");
      continue;
    }
    if (spec->kind == ValueKind::table) {
      diagnostics.add(at, o.key,
                      "is a table; set one of its keys instead, e.g. --set " + o.key + "." +
                          std::string(o.key == "vehicle.inertia" ? "xx" : "KEY") + "=VALUE");
      continue;
    }
    const std::string document = "v = " + o.value;
    try {
      toml::table parsed = toml::parse(std::string_view(document), std::string_view(at.file));
      if (parsed.size() != 1 || parsed.get("v") == nullptr) {
        diagnostics.add(at, o.key, "expected a single TOML value (got '" + clipped(o.value) + "')");
        continue;
      }
      documents.push_back(std::move(parsed));
      layer.leaves[o.key] = Entry{documents.back().get("v"), at, at};
    } catch (const toml::parse_error& e) {
      std::string message = "'" + clipped(o.value) + "' is not a TOML value (" + std::string(e.description()) + ")";
      if ((spec->kind == ValueKind::string || spec->kind == ValueKind::string_array) && !o.value.empty() &&
          o.value.front() != '"' && o.value.front() != '\'' && o.value.front() != '[')
        message += "; TOML strings need quotes, e.g. --set '" + o.key + "=\"" + clipped(o.value) + "\"'";
      diagnostics.add(at, o.key, message);
    }
  }
}

}  // namespace

// ---- loading ---------------------------------------------------------------------------------

Scenario load_scenario(const std::string& path, const std::vector<Override>& overrides) {
  const std::string text = read_text_file(fs::path(path), "scenario file", "");
  return load_scenario_text(text, path, overrides);
}

Scenario load_scenario_text(std::string_view text, const std::string& display_path,
                            const std::vector<Override>& overrides) {
  Diagnostics diagnostics(display_path);
  const toml::table root = parse_toml(text, display_path);
  Layer scenario_layer;
  flatten(root, "", false, scenario_layer, diagnostics);

  std::vector<toml::table> override_documents;
  Layer override_layer;
  add_overrides(overrides, override_documents, override_layer, diagnostics);

  // The vehicle file named by vehicle.file (an override may name another), relative to the
  // scenario file's folder.
  Layer vehicle_layer;
  toml::table vehicle_document;
  std::string vehicle_file;
  {
    const auto find = [](const Layer& layer) -> const Entry* {
      const auto it = layer.leaves.find("vehicle.file");
      return it == layer.leaves.end() ? nullptr : &it->second;
    };
    const Entry* file = find(override_layer);
    if (file == nullptr) file = find(scenario_layer);
    if (file != nullptr && file->node->is_string()) {
      const fs::path relative(file->node->as_string()->get());
      const fs::path resolved =
          relative.is_absolute() ? relative : (fs::path(display_path).parent_path() / relative).lexically_normal();
      vehicle_file = resolved.string();
      // "FILE:L:C: vehicle.file: ", or "--set vehicle.file: " (that location names the key already).
      const std::string context = file->value_at.str() + (file->value_at.line == 0 ? ": " : ": vehicle.file: ");
      const std::string vehicle_text = read_text_file(resolved, "vehicle file", context);
      vehicle_document = parse_toml(vehicle_text, vehicle_file);
      flatten(vehicle_document, "", true, vehicle_layer, diagnostics);
    }
  }

  // Merge: vehicle file < scenario < --set, key by key.
  Layer merged = vehicle_layer;
  for (const auto& [key, entry] : scenario_layer.leaves) merged.leaves[key] = entry;
  for (const auto& [key, entry] : override_layer.leaves) merged.leaves[key] = entry;
  merged.invalid.insert(scenario_layer.invalid.begin(), scenario_layer.invalid.end());
  for (const auto& [key, at] : scenario_layer.tables) {
    // A missing vehicle key is reported in the vehicle file's [vehicle], where it belongs.
    if (key == "vehicle" && merged.tables.count(key) != 0) continue;
    merged.tables[key] = at;
  }

  Reader reader(merged, Location{display_path, 1, 1}, diagnostics);
  Scenario s;
  s.path = display_path;
  s.vehicle.file = vehicle_file;
  bool trim_ok = false;
  validate_top(reader, s);
  const bool vehicle_ok = validate_vehicle(reader, s);
  validate_plant(reader, s, vehicle_ok);
  validate_trim(reader, s, trim_ok);
  validate_controller(reader, s, trim_ok);
  validate_sensor(reader, s);
  validate_initial(reader, s);
  validate_gust(reader, s, trim_ok);
  validate_simulation(reader, s);
  validate_sweep(reader, s);

  if (diagnostics.empty()) {
    const auto normalization = Normalizationd::create(s.vehicle.body, s.trim.trim, s.trim.reference_speed);
    if (normalization.status() == Status::scale_not_representable) {
      reader.problem(unrepresentable_scale_key(s),
                     "the scales of Sec. VII.B overflow or underflow double precision (m_s = " +
                         format_number(s.vehicle.mass) + ", ||I_M|| = " + format_number(s.vehicle.body.inertia_norm()) +
                         ", U0 = " + format_number(s.trim.reference_speed) +
                         "): give the vehicle and trim in units where they are moderate numbers");
    } else if (!normalization.ok()) {
      reader.problem("trim.reference_speed", describe(normalization.status()));
    } else {
      s.normalization = normalization.value();
    }
  }
  if (!diagnostics.empty()) throw ScenarioError(diagnostics.sorted());

  for (const auto& [key, entry] : merged.leaves) s.locations[key] = entry.value_at;
  for (const auto& [key, at] : merged.tables) s.locations.emplace(key, at);
  return s;
}

}  // namespace nlhinf::cli
