#pragma once
/// @file
/// The mode concept: the one surface every control mode (the paper's laws of Secs. IV–VI, the open
/// loop, and laws to come) presents to the closed loop, the sampled-data controller, the designs
/// and the command-line tool, and the traits class that states each mode's properties (in the
/// spirit of manif's LieGroupProperties).
///
/// A mode `M<Scalar>` (M a class template over the scalar) provides:
///
///   Properties            ModeProperties<M<Scalar>>: the traits below
///   State                 the mode's own state x (the paper's layout: Eqs. 16, 35, 46a, ...)
///   create(body, trim, weights, gains) → Result<M>    the only way to make one (no default
///                         constructor: a mode without gains cannot exist); validates through
///                         validate_mode_inputs<M> (the trim rule of its Sec. III, weights, gains)
///   state(Deviation) → State, and deviation(State) → Deviation   the state layout
///   body(), trim(), weights(), gains()                 what it was made from
///   control(x) → Vector6  u = [u_σ; u_ω] (physical or normalized units, as its data)
///   lyapunov(x)           E (NaN when the mode has none)
///   performance(x) → PerformanceParts   h1² split into the part that scales with m_s U0² under
///                         normalization and the dimensionless attitude part
///   drift(x), input_matrix(), dynamics(x, u, d)       f, g1 = g2 and ẋ = f + g1 d + g2 u
///   and, with a certificate: lyapunov_gradient(x), hjpdi(x), certificate(), schur_test(),
///   certificate_coordinates(x) (the vector the certificate acts on), gain_bounds(...) (the
///   analytic bounds, static).
///
/// Adding a law: its header (with its ModeProperties), its tests, and one line in
/// control/modes.hpp, the one place a mode's name maps to its type.

#include <cmath>
#include <limits>

#include "nlhinf/core/attitude.hpp"
#include "nlhinf/core/gains.hpp"
#include "nlhinf/core/mass_properties.hpp"
#include "nlhinf/core/normalization.hpp"
#include "nlhinf/core/rigid_body.hpp"
#include "nlhinf/core/status.hpp"
#include "nlhinf/core/weights.hpp"

namespace nlhinf {

/// What every mode reads: the vehicle's deviation from its trim, σ = Σ − Σ0 and ω = Ω − Ω0
/// (physical units, body axes), and its attitude q = [η, ε] (the attitude error of the modes that
/// steer the body axes onto the reference axes; ERRATA 7).
template <class Scalar>
struct Deviation {
  Vector3<Scalar> sigma = Vector3<Scalar>::Zero();              ///< σ
  Vector3<Scalar> omega = Vector3<Scalar>::Zero();              ///< ω
  Quaternion<Scalar> attitude = identity_quaternion<Scalar>();  ///< q
};

using Deviationd = Deviation<double>;
using Deviationf = Deviation<float>;

/// h1² of a mode (Eqs. 21, 37, 46b, 50b) in two parts: `kinetic` scales with m_s U0² under the
/// normalization of Sec. VII.B, `attitude` (ρη D², Eq. 37) is dimensionless.
template <class Scalar>
struct PerformanceParts {
  Scalar kinetic{};   ///< ½ρσ m_s σᵀσ + ½ρω ωᵀI_M ω, as far as the mode has them
  Scalar attitude{};  ///< ρη D², D = 2 arccos|η| (Eq. 36); 0 for modes without attitude feedback

  /// h1ᵀh1.
  [[nodiscard]] Scalar squared() const noexcept { return kinetic + attitude; }
  /// h1.
  [[nodiscard]] Scalar h1() const noexcept {
    using std::sqrt;
    return sqrt(kinetic + attitude);
  }
  /// The sum of two loops' parts (hover: Eq. 50b + Eq. 46b).
  [[nodiscard]] PerformanceParts operator+(const PerformanceParts& other) const noexcept {
    return {kinetic + other.kinetic, attitude + other.attitude};
  }
};

using PerformancePartsd = PerformanceParts<double>;
using PerformancePartsf = PerformanceParts<float>;

/// ½ρσ m_s σᵀσ: the velocity part of Eqs. (21), (37), (50b).
template <class Scalar>
[[nodiscard]] EIGEN_ALWAYS_INLINE Scalar velocity_performance(const MassProperties<Scalar>& body,
                                                              const DesignWeights<Scalar>& w,
                                                              const Vector3<Scalar>& sigma) noexcept {
  return Scalar(0.5) * w.rho_sigma * body.mass() * sigma.squaredNorm();
}

/// ½ρω ωᵀI_M ω: the rate part of Eqs. (21), (37), (46b).
template <class Scalar>
[[nodiscard]] EIGEN_ALWAYS_INLINE Scalar rate_performance(const MassProperties<Scalar>& body,
                                                          const DesignWeights<Scalar>& w,
                                                          const Vector3<Scalar>& omega) noexcept {
  return Scalar(0.5) * w.rho_omega * omega.dot(body.inertia() * omega);
}

/// ρη D² with D = 2 arccos|η| of Eq. (36): the attitude part of Eqs. (37), (46b).
template <class Scalar>
[[nodiscard]] Scalar attitude_performance(const DesignWeights<Scalar>& w, const Quaternion<Scalar>& q) noexcept {
  const Scalar d = geodesic_distance(q);
  return w.rho_eta * d * d;
}

/// The trims a mode is derived for (Sec. III).
enum class TrimRequirement {
  any,             ///< Σ0, Ω0 arbitrary (Sec. III.A)
  zero_body_rate,  ///< Ω0 = 0 (Sec. III.B): trim_body_rate_not_zero otherwise
  hover,           ///< Σ0 = Ω0 = 0 (Sec. III.C): trim_not_hover otherwise
};

/// ok when `trim` is finite (non_finite_input) and meets the requirement.
template <class Scalar>
[[nodiscard]] Status validate(const Trim<Scalar>& trim, TrimRequirement requirement) noexcept {
  if (!trim.finite()) return Status::non_finite_input;
  switch (requirement) {
    case TrimRequirement::any: return Status::ok;
    case TrimRequirement::zero_body_rate:
      return trim.body_rate.isZero(Scalar(0)) ? Status::ok : Status::trim_body_rate_not_zero;
    case TrimRequirement::hover:
      return trim.velocity.isZero(Scalar(0)) && trim.body_rate.isZero(Scalar(0)) ? Status::ok : Status::trim_not_hover;
  }
  return Status::ok;
}

/// The properties of a mode: specialized by every mode header. Members (all static constexpr):
///   name              the scenario-file spelling ("velocity_body_rate", ...)
///   law               the equations of its control law, for messages ("Eq. (31)")
///   certificate_name  its certificate, for messages ("M of Eq. (28)"); "" without one
///   has_attitude      the law reads the attitude q (the loop's linear part then includes it)
///   has_lyapunov      lyapunov() is a Lyapunov function (else NaN)
///   has_certificate   certificate(), hjpdi(), gain_bounds() exist: the designs apply
///   gains             the GainSet the law feeds back
///   trim              its TrimRequirement
///   state_size        the size of State
///   certificate_size  the size of the certificate matrix (0 without one)
template <class Mode>
struct ModeProperties;

/// The checks every create() makes, from the mode's properties: the trim (finite, its
/// requirement), the weights (validate: γ > ρu, every ρ > 0; a mode without gains reads only
/// ρσ and ρω) and the gains it uses (finite and > 0). Statuses as those functions return them.
template <class Mode, class Scalar>
[[nodiscard]] Status validate_mode_inputs(const Trim<Scalar>& trim, const DesignWeights<Scalar>& weights,
                                          const ControlGains<Scalar>& gains) noexcept {
  using P = ModeProperties<Mode>;
  Status s = Status::ok;
  if constexpr (P::gains.count() > 0) {
    s = validate(weights);
  } else {
    s = validate_weight(weights.rho_sigma);
    if (s == Status::ok) s = validate_weight(weights.rho_omega);
  }
  if (s == Status::ok) s = validate(trim, P::trim);
  if (s == Status::ok) s = validate(gains, P::gains);
  return s;
}

/// What a mode is made from: the vehicle, the trim, the weights and the feedback gains, in one
/// consistent unit system (physical, or normalized by Sec. VII.B). Mode classes derive from it.
template <class Scalar>
class ModeData {
 public:
  [[nodiscard]] const MassProperties<Scalar>& body() const noexcept { return body_; }
  [[nodiscard]] const Trim<Scalar>& trim() const noexcept { return trim_; }
  [[nodiscard]] const DesignWeights<Scalar>& weights() const noexcept { return weights_; }
  [[nodiscard]] const ControlGains<Scalar>& gains() const noexcept { return gains_; }

 protected:
  ModeData(const MassProperties<Scalar>& body, const Trim<Scalar>& trim, const DesignWeights<Scalar>& weights,
           const ControlGains<Scalar>& gains) noexcept
      : body_(body), trim_(trim), weights_(weights), gains_(gains) {}

  /// 1/ρu², the factor of every law (Eq. 6: u = −(1/ρu²) g2ᵀ ∂E/∂x).
  [[nodiscard]] Scalar inverse_rho_u_squared() const noexcept { return Scalar(1) / (weights_.rho_u * weights_.rho_u); }

 private:
  MassProperties<Scalar> body_;
  Trim<Scalar> trim_;
  DesignWeights<Scalar> weights_;
  ControlGains<Scalar> gains_;
};

/// The same mode for the normalized problem of Sec. VII.B: the normalized vehicle and trim and the
/// barred gains (Eq. 58), the same weights. `mode` must be in the physical units of `n`.
template <class Mode, class Scalar>
[[nodiscard]] Mode normalized(const Mode& mode, const Normalization<Scalar>& n) noexcept {
  return Mode::create(n.normalize(mode.body()), n.normalize(mode.trim()), mode.weights(), n.normalize(mode.gains()))
      .value();
}

/// margin × each analytic bound of a mode with a certificate, in the order of Sec. VII.D.1: Cσ
/// and Cωε first, then Cω at those values (Eqs. 30, 43, 49, 53). A gain is +∞ or NaN where its
/// bound leaves none (γ ≤ ρu, or Cσ below its own bound).
template <class Mode, class Scalar>
[[nodiscard]] ControlGains<Scalar> scaled_gain_bounds(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                                      const DesignWeights<Scalar>& weights, Scalar margin) noexcept {
  const ControlGains<Scalar> first = Mode::gain_bounds(body, trim, weights, ControlGains<Scalar>{});
  ControlGains<Scalar> g{margin * first.c_sigma, Scalar(0), margin * first.c_omega_eps};
  constexpr GainSet used = ModeProperties<Mode>::gains;
  if (!used.c_sigma) g.c_sigma = Scalar(0);
  if (!used.c_omega_eps) g.c_omega_eps = Scalar(0);
  if (used.c_omega) g.c_omega = margin * Mode::gain_bounds(body, trim, weights, g).c_omega;
  return g;
}

}  // namespace nlhinf
