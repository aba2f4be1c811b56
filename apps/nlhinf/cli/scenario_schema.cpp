#include "cli/scenario_schema.hpp"

#include <algorithm>
#include <limits>

#include <nlhinf/control/sampled_controller.hpp>
#include <nlhinf/core/mass_properties.hpp>
#include <nlhinf/core/normalization.hpp>
#include <nlhinf/core/plant.hpp>
#include <nlhinf/core/weights.hpp>
#include <nlhinf/design/problem.hpp>
#include <nlhinf/gust/parameters.hpp>
#include <nlhinf/sim/options.hpp>

#include "cli/choices.hpp"

namespace nlhinf::cli {
namespace {

using K = ValueKind;

// The rules, each deciding by the library function that owns it.
const NumberRule kMass{" > 0", [](double x) { return validate_mass(x) == Status::ok; }};
const NumberRule kInertiaComponent{"", [](double) { return true; }};  // I_M as a whole: MassProperties::create
const NumberRule kSpan{" > 0", [](double x) { return validate_span(x) == Status::ok; }};
const NumberRule kSpeed{" > 0", [](double x) { return validate_speed(x) == Status::ok; }};
const NumberRule kWeight{" > 0", [](double x) { return validate_weight(x) == Status::ok; }};
// A gain the mode does not use may be given as 0; those it uses must be > 0 (validate_mode_inputs).
const NumberRule kGiven{" >= 0", [](double x) { return x >= 0; }};
const NumberRule kMargin{" > 1", [](double x) { return is_valid_margin(x); }};
// The tool asks β < 0 (λmax ≤ β must certify λmax < 0); the library takes any β (infeasible when β ≥ 0).
const NumberRule kBeta{" < 0", [](double x) { return x < 0; }};
const NumberRule kEnergy{" > 0", [](double x) { return is_valid_energy(x); }};
const NumberRule kDelayMargin{" > 0", [](double x) { return sim::is_positive_time(x); }};
const NumberRule kCrossover{" > 0", [](double x) { return x > 0; }};
const NumberRule kSampleRate{" > 0", [](double x) { return sim::is_valid_sample_rate(x); }};
const NumberRule kLimit{" > 0", [](double x) { return validate_limit(x) == Status::ok; }};
const NumberRule kScaleLength{" > 0", [](double x) { return validate_scale_length(x) == Status::ok; }};
const NumberRule kIntensity{" >= 0", [](double x) { return validate_intensity(x) == Status::ok; }};
const NumberRule kSeed{" >= 0", [](double x) { return x >= 0; }};  // Philox takes an unsigned 64-bit seed
const NumberRule kSampleTime{" > 0", [](double x) { return validate_sample_time(x) == Status::ok; }};
const NumberRule kCorrelationTime{" > 0", [](double x) { return validate_correlation_time(x) == Status::ok; }};
const NumberRule kTime{" > 0", [](double x) { return sim::is_positive_time(x); }};
const NumberRule kTolerance{" > 0", [](double x) { return sim::is_valid_tolerance(x); }};
const NumberRule kStepCount{" >= 1", [](double x) { return sim::is_valid_step_count(x); }};
// [plant]: the rules of the plant model's own parameters (core/plant.hpp).
const NumberRule kScale{" > 0", [](double x) { return is_valid_plant_scale(x); }};
const NumberRule kLag{" >= 0", [](double x) { return is_valid_lag(x); }};
const NumberRule kSensorNoise{" >= 0", [](double x) { return is_valid_sensor_noise(x); }};
const NumberRule kActuatorFrequency{" > 0", [](double x) { return is_valid_actuator_frequency(x); }};
const NumberRule kActuatorDamping{" > 0", [](double x) { return is_valid_actuator_damping(x); }};
const NumberRule kRateLimit{" >= 0", [](double x) { return x >= 0; }};  // 0: none (stored as +inf)

const std::vector<std::string_view> kModes = choice_names<ModeId>();
const std::vector<std::string_view> kDesigns = choice_names<DesignMethod>();

std::vector<KeySpec> make_keys() {
  // clang-format off
  return {
    {"schema", K::integer, nullptr, {}, false, false},
    {"units", K::string, nullptr, choice_names<UnitSystem>(), false, false},

    {"vehicle", K::table, nullptr, {}, false, true},
    {"vehicle.file", K::string, nullptr, {}, false, false},
    {"vehicle.name", K::string, nullptr, {}, false, true},
    {"vehicle.mass", K::number, &kMass, {}, true, true},
    {"vehicle.inertia", K::table, nullptr, {}, false, true},
    {"vehicle.inertia.xx", K::number, &kInertiaComponent, {}, true, true},
    {"vehicle.inertia.yy", K::number, &kInertiaComponent, {}, true, true},
    {"vehicle.inertia.zz", K::number, &kInertiaComponent, {}, true, true},
    {"vehicle.inertia.xy", K::number, &kInertiaComponent, {}, true, true},
    {"vehicle.inertia.xz", K::number, &kInertiaComponent, {}, true, true},
    {"vehicle.inertia.yz", K::number, &kInertiaComponent, {}, true, true},
    {"vehicle.span", K::number, &kSpan, {}, true, true},

    {"plant", K::table, nullptr, {}, false, false},
    {"plant.mass", K::number, &kMass, {}, true, false},
    {"plant.mass_scale", K::number, &kScale, {}, true, false},
    {"plant.inertia", K::table, nullptr, {}, false, false},
    {"plant.inertia.xx", K::number, &kInertiaComponent, {}, true, false},
    {"plant.inertia.yy", K::number, &kInertiaComponent, {}, true, false},
    {"plant.inertia.zz", K::number, &kInertiaComponent, {}, true, false},
    {"plant.inertia.xy", K::number, &kInertiaComponent, {}, true, false},
    {"plant.inertia.xz", K::number, &kInertiaComponent, {}, true, false},
    {"plant.inertia.yz", K::number, &kInertiaComponent, {}, true, false},
    {"plant.inertia_scale", K::number, &kScale, {}, true, false},
    {"plant.actuator_time_constant", K::channels, &kLag, {}, true, false},
    {"plant.actuator_natural_frequency", K::channels, &kActuatorFrequency, {}, true, false},
    {"plant.actuator_damping", K::channels, &kActuatorDamping, {}, true, false},
    {"plant.actuator_rate_limit", K::channels, &kRateLimit, {}, true, false},
    {"plant.delay", K::number, &kLag, {}, true, false},

    {"sensor", K::table, nullptr, {}, false, false},
    {"sensor.velocity_bias", K::vector3, nullptr, {}, false, false},
    {"sensor.rate_bias", K::vector3, nullptr, {}, false, false},
    {"sensor.attitude_bias_deg", K::vector3, nullptr, {}, false, false},
    {"sensor.velocity_noise", K::vector3, &kSensorNoise, {}, false, false},
    {"sensor.rate_noise", K::vector3, &kSensorNoise, {}, false, false},
    {"sensor.attitude_noise_deg", K::vector3, &kSensorNoise, {}, false, false},
    {"sensor.seed", K::integer, &kSeed, {}, true, false},

    {"trim", K::table, nullptr, {}, false, false},
    {"trim.velocity", K::vector3, nullptr, {}, false, false},
    {"trim.body_rate", K::vector3, nullptr, {}, false, false},
    {"trim.reference_speed", K::number, &kSpeed, {}, true, false},

    {"controller", K::table, nullptr, {}, false, false},
    {"controller.mode", K::string, nullptr, kModes, true, false},
    {"controller.gamma", K::number, &kWeight, {}, true, false},
    {"controller.rho_sigma", K::number, &kWeight, {}, true, false},
    {"controller.rho_omega", K::number, &kWeight, {}, true, false},
    {"controller.rho_eta", K::number, &kWeight, {}, true, false},
    {"controller.rho_u", K::number, &kWeight, {}, true, false},
    {"controller.design", K::string, nullptr, kDesigns, true, false},
    {"controller.gains", K::string, nullptr, choice_names<GainUnits>(), true, false},
    {"controller.c_sigma", K::number, &kGiven, {}, true, false},
    {"controller.c_omega", K::number, &kGiven, {}, true, false},
    {"controller.c_omega_eps", K::number, &kGiven, {}, true, false},
    {"controller.margin", K::number, &kMargin, {}, true, false},
    {"controller.beta", K::number, &kBeta, {}, true, false},
    {"controller.energy", K::number, &kEnergy, {}, true, false},
    {"controller.min_delay_margin", K::number, &kDelayMargin, {}, true, false},
    {"controller.max_crossover", K::number, &kCrossover, {}, true, false},
    {"controller.sample_rate", K::number, &kSampleRate, {}, false, false},
    {"controller.limits", K::table, nullptr, {}, false, false},
    {"controller.limits.force", K::vector3, &kLimit, {}, false, false},
    {"controller.limits.moment", K::vector3, &kLimit, {}, false, false},

    {"initial", K::table, nullptr, {}, false, false},
    {"initial.velocity_error", K::vector3, nullptr, {}, false, false},
    {"initial.rate_error", K::vector3, nullptr, {}, false, false},
    {"initial.attitude_deg", K::vector3, nullptr, {}, false, false},

    {"gust", K::table, nullptr, {}, false, false},
    {"gust.model", K::string, nullptr, choice_names<GustModel>(), true, false},
    {"gust.scale_length", K::number, &kScaleLength, {}, true, false},
    {"gust.intensity", K::number, &kIntensity, {}, true, false},
    {"gust.seed", K::integer, &kSeed, {}, true, false},
    {"gust.sample_time", K::number, &kSampleTime, {}, true, false},
    {"gust.force_intensity", K::vector3, &kIntensity, {}, false, false},
    {"gust.moment_intensity", K::vector3, &kIntensity, {}, false, false},
    {"gust.correlation_time", K::number, &kCorrelationTime, {}, true, false},

    {"simulation", K::table, nullptr, {}, false, false},
    {"simulation.duration", K::number, &kTime, {}, true, false},
    {"simulation.output_step", K::number, &kTime, {}, true, false},
    {"simulation.rtol", K::number, &kTolerance, {}, true, false},
    {"simulation.atol", K::number, &kTolerance, {}, true, false},
    {"simulation.method", K::string, nullptr, choice_names<sim::Method>(), true, false},
    {"simulation.substeps", K::integer, &kStepCount, {}, true, false},
    {"simulation.max_step", K::number, &kTime, {}, true, false},
    {"simulation.max_steps", K::integer, &kStepCount, {}, true, false},
    {"simulation.initial_step", K::number, &kTime, {}, true, false},

    {"sweep", K::table, nullptr, {}, false, false},
    {"sweep.parameter", K::string, nullptr, {}, false, false},
    {"sweep.values", K::scalar_array, nullptr, {}, false, false},
    {"sweep.seeds", K::integer_array, &kSeed, {}, false, false},
    {"sweep.designs", K::string_array, nullptr, kDesigns, false, false},
    {"sweep.random", K::distributions, nullptr, {}, false, false},
    {"sweep.samples", K::integer, &kStepCount, {}, false, false},
    {"sweep.random_seed", K::integer, &kSeed, {}, false, false},
  };
  // clang-format on
}

std::string_view parent_of(std::string_view path) {
  const auto dot = path.rfind('.');
  return dot == std::string_view::npos ? std::string_view() : path.substr(0, dot);
}

std::string_view leaf_of(std::string_view path) {
  const auto dot = path.rfind('.');
  return dot == std::string_view::npos ? path : path.substr(dot + 1);
}

std::string range_text(const KeySpec& spec) { return spec.rule != nullptr ? spec.rule->text : ""; }

std::string choices_text(const std::vector<std::string_view>& choices) {
  std::string out;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (i != 0) out += i + 1 == choices.size() ? " or " : ", ";
    out += '"';
    out += choices[i];
    out += '"';
  }
  return out;
}

// How far two key names may be apart and still be suggested: 1 edit for short names, up to 3.
std::size_t tolerance(std::string_view name) { return name.size() <= 3 ? 1 : name.size() <= 6 ? 2 : 3; }

}  // namespace

const std::vector<KeySpec>& scenario_keys() {
  static const std::vector<KeySpec> keys = make_keys();
  return keys;
}

const KeySpec* find_key(std::string_view path) {
  for (const KeySpec& k : scenario_keys())
    if (k.path == path) return &k;
  return nullptr;
}

std::string describe_expected(const KeySpec& spec) {
  switch (spec.kind) {
    case ValueKind::table: return "a table";
    case ValueKind::integer: return "an integer" + range_text(spec);
    case ValueKind::number: return "a number" + range_text(spec);
    case ValueKind::string: return spec.choices.empty() ? "a string" : choices_text(spec.choices);
    case ValueKind::vector3: return "an array of 3 numbers" + range_text(spec);
    case ValueKind::channels:
      return "a number" + range_text(spec) + " or an array of 6 (fx, fy, fz, l, m, n), each" + range_text(spec);
    case ValueKind::integer_array: return "a non-empty array of integers" + range_text(spec);
    case ValueKind::string_array:
      return spec.choices.empty() ? "a non-empty array of strings"
                                  : "a non-empty array of strings, each " + choices_text(spec.choices);
    case ValueKind::scalar_array: return "a non-empty array of values of the key sweep.parameter names";
    case ValueKind::distributions:
      return "a non-empty table of key paths, each { normal = [mean, sd] } or { uniform = [low, high] }";
  }
  return "a value";
}

bool in_range(const KeySpec& spec, double x) { return spec.rule == nullptr || spec.rule->holds(x); }

bool is_choice(const KeySpec& spec, std::string_view s) {
  return spec.choices.empty() || std::find(spec.choices.begin(), spec.choices.end(), s) != spec.choices.end();
}

std::string choice_hint(const KeySpec& spec, std::string_view value) {
  std::string_view best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  if (value.size() > 64) return {};
  for (const std::string_view c : spec.choices) {
    const std::size_t d = edit_distance(value, c);
    if (d < best_distance) {
      best = c;
      best_distance = d;
    }
  }
  if (best.empty() || best_distance > tolerance(value)) return {};
  return "did you mean \"" + std::string(best) + "\"?";
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // Optimal string alignment (restricted Damerau-Levenshtein): "rho_sgima" is 1 from "rho_sigma".
  // Three rolling rows, so a pathological key (a megabyte of text) costs O(|a|·|b|) time but only
  // O(|b|) memory; callers bound the time by skipping names far longer than any key.
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::size_t> two_back(m + 1), previous(m + 1), current(m + 1);
  for (std::size_t j = 0; j <= m; ++j) previous[j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        current[j] = std::min(current[j], two_back[j - 2] + 1);
    }
    std::swap(two_back, previous);
    std::swap(previous, current);
  }
  return previous[m];
}

std::string unknown_key_hint(std::string_view path, bool leaves_only, bool full_paths) {
  const std::string_view parent = parent_of(path);
  const std::string_view leaf = leaf_of(path);
  const auto eligible = [&](const KeySpec& k) { return !leaves_only || k.kind != ValueKind::table; };
  const auto table_keys = [&]() -> std::string {
    std::string list;
    for (const KeySpec& k : scenario_keys()) {
      if (!eligible(k) || parent_of(k.path) != parent) continue;
      if (!list.empty()) list += ", ";
      list += leaf_of(k.path);
    }
    if (list.empty())
      return !parent.empty() && find_key(parent) == nullptr ? "no table of the scenario has that name"
                                                            : "this table takes no keys";
    return parent.empty() ? "valid top-level keys: " + list : "valid keys of [" + std::string(parent) + "]: " + list;
  };
  // The distance is at least the length difference and no key path is longer than kLongestKey, so
  // a longer name cannot be within tolerance: skip the quadratic search (a 1 MB key took minutes).
  constexpr std::size_t kLongestKey = 64;
  if (path.size() > kLongestKey) return table_keys();

  // yx, zx, zy: the lower triangle of I_M, which is the upper one (edit distance alone says "xx").
  if (parent == "vehicle.inertia" && leaf.size() == 2 && leaf[0] > leaf[1] && leaf[1] >= 'x' && leaf[0] <= 'z') {
    const std::string mirrored{leaf[1], leaf[0]};
    return "did you mean '" + (full_paths ? std::string(parent) + "." + mirrored : mirrored) +
           "'? I_M is symmetric: each product of inertia is given once, as xy, xz or yz";
  }

  // 1. The nearest key of the same table.
  const KeySpec* best = nullptr;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const KeySpec& k : scenario_keys()) {
    if (!eligible(k) || parent_of(k.path) != parent) continue;
    const std::size_t dist = edit_distance(leaf, leaf_of(k.path));
    if (dist < best_distance) {
      best = &k;
      best_distance = dist;
    }
  }
  if (best != nullptr && best_distance <= tolerance(leaf))
    return "did you mean '" + std::string(full_paths ? best->path : leaf_of(best->path)) + "'?";

  // 2. The same (or a nearly same) name in another table: `gamma` under [trim] → controller.gamma.
  best = nullptr;
  best_distance = std::numeric_limits<std::size_t>::max();
  for (const KeySpec& k : scenario_keys()) {
    if (!eligible(k)) continue;
    const std::size_t dist = std::min(edit_distance(leaf, leaf_of(k.path)), edit_distance(path, k.path));
    if (dist < best_distance) {
      best = &k;
      best_distance = dist;
    }
  }
  if (best != nullptr && best_distance <= tolerance(leaf)) return "did you mean '" + std::string(best->path) + "'?";

  // 3. Nothing close: list what the table takes.
  return table_keys();
}

}  // namespace nlhinf::cli
