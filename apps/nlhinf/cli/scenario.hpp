#pragma once
/// @file
/// A scenario file (CONTRACT.md, "Scenario file"), loaded and validated.
///
/// Loading collects every problem it finds — unknown keys (with the nearest valid key), wrong
/// types, out-of-range values, missing keys, inconsistent combinations — and throws one
/// ScenarioError (exit 3) that lists them all, each as "FILE:LINE:COL: KEY: what was expected
/// (got ...)". Unreadable files — missing, folders, dangling links, or over 16 MiB (a scenario is
/// a few kB) — throw Error(ExitCode::file_io) (exit 6). The format: docs/scenario-format.md.
///
/// Semantics fixed here (the CLI's reading of the contract):
/// - `schema = 1` is required; `units` is "imperial" (default) or "si" — both are consistent unit
///   systems, so the equations are the same; the choice matters for defaults in physical units.
/// - [vehicle] is required: `mass` > 0 and `inertia = { xx, yy, zz, xy, xz, yz }` with xx, yy, zz
///   required and the products defaulting to 0. The products enter I_M with a minus sign
///   (ERRATA 9), and I_M must be symmetric positive definite (MassProperties::create).
///   `file = "PATH"` (relative to the scenario's folder) loads a file holding a [vehicle] table;
///   keys given next to `file` — and --set overrides — replace the file's, one key at a time.
///   `span` (> 0) and `name` are optional.
/// - [trim] is required: `velocity` Σ0 is required, `body_rate` Ω0 defaults to [0, 0, 0];
///   `reference_speed` (> 0) defaults to U0 = velocity[0] and is required when U0 ≤ 0.
/// - [controller] is required with `mode`. Unless the mode is open_loop, `gamma` and `rho_u` are
///   required and γ > ρu; ρσ, ρω, ρη default to 1. velocity_attitude needs Ω0 = 0, the hover
///   modes need Σ0 = Ω0 = 0. `design` defaults to "given", `gains` to "normalized".
///   design = "given" needs the gains the mode uses, each > 0: velocity_body_rate c_sigma,
///   c_omega; velocity_attitude and hover c_sigma, c_omega, c_omega_eps; hover_velocity_only
///   c_sigma. design = "bounds" needs `margin` (> 1); "min_energy" needs `beta`;
///   "max_convergence" needs `energy` (> 0). Gains a mode does not use may be given (≥ 0).
/// - [initial], [gust], [simulation] and [sweep] are optional and only type- and range-checked
///   here (later commands use them): every number finite, durations and steps > 0,
///   output_step ≤ duration, intensity ≥ 0, substeps ≥ 1, seeds ≥ 0, max_steps ≥ 1; a gust model
///   is checked against the vehicle and trim: "dryden" needs vehicle.span, gust.scale_length and a
///   moving trim (|Σ0| > 0; ERRATA 13: use "gauss_markov" at hover), "gauss_markov" needs
///   force_intensity, moment_intensity (each ≥ 0) and correlation_time; [sweep] needs `parameter`
///   (a scalar key path) and a non-empty `values` array whose entries are valid for that key.
///   duration / output_step (output rows) and, with a gust, duration / sample_time (holds) are at
///   most 1e9, so the time grids stay exact and a run can end.
/// - The scales of the normalization (Sec. VII.B) must be finite, non-zero doubles (m_s = 1e-308
///   is refused, naming the key furthest from 1 in magnitude).
/// - `--set KEY=VALUE` replaces one scalar or array key with VALUE in TOML value syntax before
///   validation; its problems are reported as "--set KEY".

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <nlhinf/core/gains.hpp>
#include <nlhinf/core/mass_properties.hpp>
#include <nlhinf/core/normalization.hpp>
#include <nlhinf/core/rigid_body.hpp>
#include <nlhinf/core/weights.hpp>

#include "cli/errors.hpp"

namespace nlhinf::cli {

enum class Units { imperial, si };
enum class Mode { velocity_body_rate, velocity_attitude, hover, hover_velocity_only, open_loop };
enum class DesignMethod { given, bounds, min_energy, max_convergence };
enum class GainUnits { normalized, physical };
enum class GustModel { none, dryden, gauss_markov };
enum class IntegrationMethod { adams, bdf, rk4_hold, exponential_rk4, exponential_rk4_gust };

/// The scenario-file spelling of each enumerator ("velocity_body_rate", "given", ...).
[[nodiscard]] std::string_view name_of(Units u) noexcept;
[[nodiscard]] std::string_view name_of(Mode m) noexcept;
[[nodiscard]] std::string_view name_of(DesignMethod d) noexcept;
[[nodiscard]] std::string_view name_of(GainUnits g) noexcept;
[[nodiscard]] std::string_view name_of(GustModel g) noexcept;
[[nodiscard]] std::string_view name_of(IntegrationMethod m) noexcept;

/// The gains a mode feeds back (Eqs. 31, 45, 48, 52).
struct GainUse {
  bool c_sigma = false;
  bool c_omega = false;
  bool c_omega_eps = false;  ///< and hence Cη of Eq. (41)
};
[[nodiscard]] GainUse gains_used_by(Mode m) noexcept;

/// [vehicle], physical units of the file.
struct VehicleSpec {
  std::string name;                           ///< empty when not given
  std::string file;                           ///< the vehicle file as opened, empty when inline
  double mass = 0;                            ///< m_s
  nlhinf::InertiaComponents<double> inertia;  ///< as printed; I_M = inertia_matrix(inertia)
  std::optional<double> span;                 ///< wing span b (rotor diameter for a helicopter)
  nlhinf::MassPropertiesd body;               ///< validated m_s, I_M
};

/// [trim], physical units.
struct TrimSpec {
  nlhinf::Trim<double> trim;           ///< Σ0, Ω0
  double reference_speed = 0;          ///< U0 of the normalization (> 0)
  bool reference_speed_given = false;  ///< false: it is velocity[0]
};

/// [controller].
struct ControllerSpec {
  Mode mode = Mode::open_loop;
  nlhinf::DesignWeightsd weights;  ///< γ, ρσ, ρω, ρη, ρu (core defaults where not given)
  DesignMethod design = DesignMethod::given;
  GainUnits gains = GainUnits::normalized;
  std::optional<double> c_sigma, c_omega, c_omega_eps;  ///< in the units of `gains`
  std::optional<double> margin, beta, energy;
  /// Sampled-data controller (control/sampled_controller.hpp): the rate f_s (Hz) of the
  /// zero-order hold; absent = the continuous law. Limits: |u_σ,i| ≤ force_limit(i) (lbf or N),
  /// |u_ω,i| ≤ moment_limit(i) (ft*lbf or N*m); +infinity where not given.
  std::optional<double> sample_rate;
  nlhinf::Vector3<double> force_limit = nlhinf::Vector3<double>::Constant(std::numeric_limits<double>::infinity());
  nlhinf::Vector3<double> moment_limit = nlhinf::Vector3<double>::Constant(std::numeric_limits<double>::infinity());
  bool force_limit_given = false;
  bool moment_limit_given = false;
};

/// [initial]: deviations from trim at t = 0 (zero where not given).
struct InitialSpec {
  nlhinf::Vector3<double> velocity_error = nlhinf::Vector3<double>::Zero();  ///< σ(0)
  nlhinf::Vector3<double> rate_error = nlhinf::Vector3<double>::Zero();      ///< ω(0), rad/s
  nlhinf::Vector3<double> attitude_deg = nlhinf::Vector3<double>::Zero();    ///< φ, θ, ψ (3-2-1), degrees
};

/// [gust] (no defaults are applied here: the commands that simulate choose them).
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

/// [simulation] (no defaults applied here: `run` chooses them, docs/simulation.md).
struct SimulationSpec {
  std::optional<double> duration, output_step, rtol, atol;
  std::optional<double> max_step, initial_step;  ///< CVODE largest / first step (s)
  std::optional<IntegrationMethod> method;       ///< empty: `run` picks (rk4_hold with a gust, adams without)
  std::optional<std::int64_t> substeps;
  std::optional<std::int64_t> max_steps;  ///< step budget of the whole run
};

/// One entry of sweep.values: a number, an integer or a string, as the swept key takes.
using SweepValue = std::variant<double, std::int64_t, std::string>;

/// [sweep].
struct SweepSpec {
  std::string parameter;
  std::vector<SweepValue> values;
  std::vector<std::int64_t> seeds;
  std::vector<DesignMethod> designs;
};

/// A validated scenario.
struct Scenario {
  std::string path;  ///< the scenario file as the user named it
  int schema = 1;
  Units units = Units::imperial;
  VehicleSpec vehicle;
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

/// One `--set KEY=VALUE` override: KEY a dotted key path, VALUE in TOML value syntax.
struct Override {
  std::string key;
  std::string value;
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
