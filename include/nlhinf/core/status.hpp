#pragma once
/// @file
/// Status codes of the real-time core. Nothing in the core throws: a function that can fail
/// returns a Status, or a Result<T> that carries one (Eigen's ComputationInfo style).

#include <optional>
#include <utility>

#include "nlhinf/core/assert.hpp"

namespace nlhinf {

/// Why a core computation refused its input (or `ok`).
enum class Status {
  ok = 0,
  non_finite_input,               ///< a NaN or infinity was passed in
  non_positive_mass,              ///< mass must be > 0
  inertia_not_symmetric,          ///< I_M must equal its transpose
  inertia_not_positive_definite,  ///< I_M must be symmetric positive definite
  inertia_ill_conditioned,        ///< I_M is positive definite but numerically singular (MassProperties)
  non_positive_speed,             ///< the normalization reference speed must be > 0
  scale_not_representable,        ///< a scale of the normalization (Sec. VII.B) over- or underflows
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
  mode_without_certificate,       ///< the mode has no gains, certificate or bounds to design (the open loop)
};

/// A short English description of a status, for messages.
[[nodiscard]] constexpr const char* describe(Status status) noexcept {
  switch (status) {
    case Status::ok: return "ok";
    case Status::non_finite_input: return "a value is NaN or infinite";
    case Status::non_positive_mass: return "mass must be positive";
    case Status::inertia_not_symmetric: return "inertia matrix is not symmetric";
    case Status::inertia_not_positive_definite: return "inertia matrix is not positive definite";
    case Status::inertia_ill_conditioned:
      return "inertia matrix is too ill-conditioned (its inverse would be rounding noise)";
    case Status::non_positive_speed:
      return "speed must be positive (normalization reference speed; Dryden gust airspeed: "
             "Dryden is singular at hover, use the Gauss-Markov gust model there)";
    case Status::scale_not_representable:
      return "a scale of the normalization (Sec. VII.B) overflows or underflows the floating-point type";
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
    case Status::mode_without_certificate: return "the mode has no feedback gains, certificate or bounds to design";
  }
  return "unknown status";
}

/// A value, or the status of the computation that could not produce it. A failed Result holds no
/// value: reading it (value()) is a programming error that stops the program (NLHINF_ENSURE),
/// never a silent default — check ok() first, as Eigen's decompositions ask for info().
template <class T>
class Result {
 public:
  /// Success: holds `value`.
  Result(T value) noexcept : status_(Status::ok), value_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  /// Failure: `status` says why (not Status::ok).
  Result(Status status) noexcept : status_(status) {  // NOLINT(google-explicit-constructor)
    NLHINF_ASSERT(status != Status::ok);
  }

  [[nodiscard]] Status status() const noexcept { return status_; }
  [[nodiscard]] bool ok() const noexcept { return status_ == Status::ok; }
  [[nodiscard]] explicit operator bool() const noexcept { return ok(); }

  /// The value; only for a successful Result.
  [[nodiscard]] const T& value() const& noexcept {
    NLHINF_ENSURE(ok());
    return *value_;
  }
  [[nodiscard]] T& value() & noexcept {
    NLHINF_ENSURE(ok());
    return *value_;
  }
  [[nodiscard]] T&& value() && noexcept {
    NLHINF_ENSURE(ok());
    return std::move(*value_);
  }

 private:
  Status status_;
  std::optional<T> value_;
};

}  // namespace nlhinf
