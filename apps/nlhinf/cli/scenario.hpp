#pragma once
/// @file
/// A scenario file (docs/scenario-format.md), loaded and validated.
///
/// Loading collects every problem it finds — unknown keys (with the nearest valid key), wrong
/// types, values a rule refuses, missing keys, inconsistent combinations — and throws one
/// ScenarioError (exit 3) that lists them all, each as "FILE:LINE:COL: KEY: what was expected
/// (got ...)". Unreadable files — missing, folders, dangling links, or over 16 MiB (a scenario is
/// a few kB) — throw Error(ExitCode::file_io) (exit 6).
///
/// The loader checks syntax and types; every rule on the values is the library's (the schema names
/// each number's rule, and the vehicle, the trim, the mode, the gust filters, the normalization and
/// the simulation options are validated by the objects the commands will build, their statuses
/// mapped to the offending key). What the tool adds of its own: which keys each mode and design
/// need, `limits` only with `sample_rate`, β < 0 for min_energy.
///
/// `--set KEY=VALUE` replaces one scalar or array key with VALUE in TOML value syntax before
/// validation; its problems are reported as "--set KEY" (or at the override's origin, for the
/// points of a sweep: the position of the value in sweep.values).

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include <nlhinf/control/modes.hpp>
#include <nlhinf/control/sampled_controller.hpp>
#include <nlhinf/core/gains.hpp>
#include <nlhinf/core/mass_properties.hpp>
#include <nlhinf/core/normalization.hpp>
#include <nlhinf/core/plant.hpp>
#include <nlhinf/core/rigid_body.hpp>
#include <nlhinf/core/units.hpp>
#include <nlhinf/core/weights.hpp>
#include <nlhinf/sim/options.hpp>

#include "cli/choices.hpp"
#include "cli/errors.hpp"

namespace nlhinf::cli {

/// [vehicle], physical units of the file.
struct VehicleSpec {
  std::string name;                           ///< empty when not given
  std::string file;                           ///< the vehicle file as opened, empty when inline
  double mass = 0;                            ///< m_s
  nlhinf::InertiaComponents<double> inertia;  ///< as printed; I_M = inertia_matrix(inertia)
  std::optional<double> span;                 ///< wing span b (rotor diameter for a helicopter)
  nlhinf::MassPropertiesd body;               ///< validated m_s, I_M
};

/// [plant]: the true vehicle (core/plant.hpp); absent, it is the model ([vehicle]) with ideal
/// actuators and no delay. Physical units of the file.
struct PlantSpec {
  bool given = false;        ///< [plant] present
  bool model_error = false;  ///< the plant's m_s or I_M differs from the model's
  nlhinf::Plantd plant;      ///< validated: body, actuators, delay

  bool sensors_given = false;  ///< [sensor] present (plant.sensors holds it)

  /// Whether the plant has actuator dynamics, a delay or sensor errors (the loop is then a
  /// sim::PlantLoop).
  [[nodiscard]] bool dynamic() const noexcept {
    return !plant.actuators.ideal() || plant.delay > 0 || !plant.sensors.ideal();
  }
};

/// [trim], physical units.
struct TrimSpec {
  nlhinf::Trim<double> trim;           ///< Σ0, Ω0
  double reference_speed = 0;          ///< U0 of the normalization (> 0)
  bool reference_speed_given = false;  ///< false: it is velocity[0]
};

/// [controller].
struct ControllerSpec {
  ModeId mode = ModeId::of<OpenLoopMode>();
  nlhinf::DesignWeightsd weights;  ///< γ, ρσ, ρω, ρη, ρu (core defaults where not given)
  DesignMethod design = DesignMethod::given;
  GainUnits gains = GainUnits::normalized;
  std::optional<double> c_sigma, c_omega, c_omega_eps;  ///< in the units of `gains`
  std::optional<double> margin, beta, energy;
  /// Implementation limits every design must meet (docs/gain-design.md#designs-under-implementation-limits):
  /// every loop-at-a-time delay margin ≥ min_delay_margin (s), every crossover ≤ max_crossover (rad/s).
  std::optional<double> min_delay_margin, max_crossover;
  /// Sampled-data controller (control/sampled_controller.hpp): the rate f_s (Hz) of the
  /// zero-order hold; absent = the continuous law. Limits per axis, physical units; +infinity
  /// where not given.
  std::optional<double> sample_rate;
  nlhinf::SaturationLimitsd limits;
  bool force_limit_given = false;
  bool moment_limit_given = false;
};

/// [initial]: deviations from trim at t = 0 (zero where not given).
struct InitialSpec {
  nlhinf::Vector3<double> velocity_error = nlhinf::Vector3<double>::Zero();  ///< σ(0)
  nlhinf::Vector3<double> rate_error = nlhinf::Vector3<double>::Zero();      ///< ω(0), rad/s
  nlhinf::Vector3<double> attitude_deg = nlhinf::Vector3<double>::Zero();    ///< φ, θ, ψ (3-2-1), degrees
};

/// [gust] as given (the defaults are applied by resolve_settings, cli/settings.hpp).
/// gauss_markov: force_intensity / moment_intensity are the rms of the body-axis disturbance
/// force [d_x, d_y, d_z] (lbf or N) and moment [d_l, d_m, d_n] (ft*lbf or N*m), correlation_time
/// the correlation time of all six (s). (Plain vectors with flags rather than optional<Vector3>:
/// gcc 12 -O3 warns falsely about the latter.)
struct GustSpec {
  GustModel model = GustModel::none;
  std::optional<double> scale_length, intensity, sample_time;
  std::optional<std::int64_t> seed;
  nlhinf::Vector3<double> force_intensity = nlhinf::Vector3<double>::Zero();
  nlhinf::Vector3<double> moment_intensity = nlhinf::Vector3<double>::Zero();
  bool force_intensity_given = false;
  bool moment_intensity_given = false;
  std::optional<double> correlation_time;
};

/// [simulation] as given (the defaults are applied by resolve_settings, cli/settings.hpp).
struct SimulationSpec {
  std::optional<double> duration, output_step, rtol, atol;
  std::optional<double> max_step, initial_step;  ///< CVODE largest / first step (s)
  std::optional<sim::Method> method;             ///< empty: chosen from the loop (cli/settings.hpp)
  std::optional<std::int64_t> substeps;
  std::optional<std::int64_t> max_steps;  ///< step budget of the whole run
};

/// One entry of sweep.values: a number, an integer or a string, as the swept key takes.
using SweepValue = std::variant<double, std::int64_t, std::string>;

/// One key of sweep.random and the distribution its samples are drawn from.
struct RandomKey {
  enum class Distribution { normal, uniform };
  std::string key;  ///< a sweepable number key that cannot change the design (plant., gust., initial.)
  Distribution distribution = Distribution::normal;
  double a = 0;  ///< normal: the mean; uniform: the low end
  double b = 0;  ///< normal: the standard deviation (>= 0); uniform: the high end (>= low)
  Location where;
};

/// [sweep].
struct SweepSpec {
  std::string parameter;  ///< empty: no grid (a Monte Carlo sweep alone)
  std::vector<SweepValue> values;
  std::vector<Location> value_locations;  ///< where each value is written
  std::vector<std::int64_t> seeds;
  std::vector<DesignMethod> designs;
  std::vector<RandomKey> random;  ///< sweep.random, sorted by key
  std::int64_t samples = 0;       ///< sweep.samples (>= 1 with random)
  std::uint64_t random_seed = 1;  ///< sweep.random_seed: the draws' own seed (not the gust's)
};

/// A validated scenario.
struct Scenario {
  std::string path;  ///< the scenario file as the user named it
  int schema = 1;
  UnitSystem units = UnitSystem::imperial;
  VehicleSpec vehicle;
  PlantSpec plant;
  TrimSpec trim;
  ControllerSpec controller;
  InitialSpec initial;
  GustSpec gust;
  SimulationSpec simulation;
  std::optional<SweepSpec> sweep;
  nlhinf::Normalizationd normalization;  ///< Sec. VII.B, from the vehicle and trim.reference_speed

  /// Where each key that was given got its value (file:line:col or --set KEY).
  std::map<std::string, Location, std::less<>> locations;

  /// The location of `key`, or the start of the scenario file when the key was not given.
  [[nodiscard]] Location where(std::string_view key) const;
};

/// One `--set KEY=VALUE` override: KEY a dotted key path, VALUE in TOML value syntax. `origin`,
/// when given, is where its problems are reported instead of "--set KEY" (a sweep's value).
struct Override {
  Override(std::string key_path, std::string toml_value, std::optional<Location> where = std::nullopt)
      : key(std::move(key_path)), value(std::move(toml_value)), origin(std::move(where)) {}
  std::string key;
  std::string value;
  std::optional<Location> origin;
};

/// Splits "KEY=VALUE" at the first '='; throws Error(ExitCode::usage) when there is none or KEY is empty.
[[nodiscard]] Override parse_override(std::string_view text);

/// Reads, merges (vehicle file < scenario < overrides) and validates the scenario at `path`.
[[nodiscard]] Scenario load_scenario(const std::string& path, const std::vector<Override>& overrides = {});

/// The same from text already in memory; `display_path` names it in messages, and relative
/// vehicle files are looked up in the folder of `display_path`.
[[nodiscard]] Scenario load_scenario_text(std::string_view text, const std::string& display_path,
                                          const std::vector<Override>& overrides = {});

}  // namespace nlhinf::cli
