#pragma once
/// @file
/// Status codes of the real-time core. Nothing in the core throws: a function that can fail
/// returns a Status, or a Result<T> that carries one (Eigen's ComputationInfo style).

namespace nlhinf {

/// Why a core computation refused its input (or `ok`).
enum class Status {
  ok = 0,
  non_finite_input,               ///< a NaN or infinity was passed in
  non_positive_mass,              ///< mass must be > 0
  inertia_not_symmetric,          ///< I_M must equal its transpose
  inertia_not_positive_definite,  ///< I_M must be symmetric positive definite
  non_positive_speed,             ///< the normalization reference speed must be > 0
  non_positive_weight,            ///< every ρ (and γ) must be > 0
  gamma_not_above_rho_u,          ///< γ ≤ ρu: Eqs. (30), (43), (49), (53) have no solution
  non_positive_gain,              ///< E > 0 needs every gain > 0 (Eqs. 25, 39, 44, 47, 51)
  trim_body_rate_not_zero,        ///< the velocity + attitude mode needs Ω0 = 0 (Sec. III.B)
  trim_not_hover,                 ///< the hover modes need Σ0 = Ω0 = 0 (Sec. III.C)
  zero_quaternion,                ///< a quaternion of zero (or non-finite) norm cannot be normalized
  non_positive_scale_length,      ///< the gust model's turbulence scale length L_w must be > 0
  non_positive_span,              ///< the gust model's wing span b must be > 0
  non_positive_sample_time,       ///< a noise hold interval (sample time) must be > 0
  negative_intensity,             ///< a gust intensity σ must be ≥ 0
  non_positive_correlation_time,  ///< a Gauss–Markov correlation time τ must be > 0
  non_positive_limit,             ///< a saturation limit must be > 0 (+∞ = that axis unlimited)
};

/// A short English description of a status, for messages.
[[nodiscard]] constexpr const char* describe(Status status) noexcept {
  switch (status) {
    case Status::ok: return "ok";
    case Status::non_finite_input: return "a value is NaN or infinite";
    case Status::non_positive_mass: return "mass must be positive";
    case Status::inertia_not_symmetric: return "inertia matrix is not symmetric";
    case Status::inertia_not_positive_definite: return "inertia matrix is not positive definite";
    case Status::non_positive_speed:
      return "speed must be positive (normalization reference speed; Dryden gust airspeed: "
             "Dryden is singular at hover, use the Gauss-Markov gust model there)";
    case Status::non_positive_weight: return "design weights (gamma, rho_*) must be positive";
    case Status::gamma_not_above_rho_u:
      return "gamma must exceed rho_u: with gamma <= rho_u the H-infinity problem has no solution";
    case Status::non_positive_gain: return "feedback gains must be positive (E > 0)";
    case Status::trim_body_rate_not_zero:
      return "the velocity + attitude mode needs a zero trim body rate (Omega0 = 0)";
    case Status::trim_not_hover: return "the hover modes need zero trim velocity and body rate";
    case Status::zero_quaternion: return "quaternion has zero or non-finite norm";
    case Status::non_positive_scale_length: return "turbulence scale length must be positive";
    case Status::non_positive_span: return "wing span must be positive";
    case Status::non_positive_sample_time: return "sample time (noise hold interval) must be positive";
    case Status::negative_intensity: return "gust intensity must not be negative";
    case Status::non_positive_correlation_time: return "Gauss-Markov correlation time must be positive";
    case Status::non_positive_limit: return "saturation limits must be positive (infinity: the axis is unlimited)";
  }
  return "unknown status";
}

/// A value together with the status of the computation that produced it. When `status` is not
/// `ok`, `value` holds a default-constructed, valid-but-meaningless object: check before use.
template <class T>
struct Result {
  Status status = Status::ok;
  T value{};

  [[nodiscard]] constexpr bool ok() const noexcept { return status == Status::ok; }
  [[nodiscard]] constexpr explicit operator bool() const noexcept { return ok(); }
};

}  // namespace nlhinf
