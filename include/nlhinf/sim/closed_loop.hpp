#pragma once
/// @file
/// The closed loop of Sec. VII as one right-hand side: vehicle (Eq. 14) + trim + a mode's control
/// law + a gust model + the disturbance it produces, and four running integrals for the metrics.
/// Real-time grade: Eigen and nlhinf headers only, fixed-size state (its size a compile-time
/// function of the law and the gust model), noexcept, allocation-free.
///
/// State layout (docs/simulation.md), physical units:
///
///   index              content
///   0-2                σ = Σ − Σ0                         velocity deviation (ft/s or m/s)
///   3-5                ω = Ω − Ω0                         body-rate deviation (rad/s)
///   6-9                q = [η, ε1, ε2, ε3]                attitude quaternion (laws with attitude only)
///   gust ...           the gust filter's states           (gust models with states only)
///   quadrature + 0     ∫ h1² dt                           physical (for rms h1)
///   quadrature + 1     ∫ h̄1² dt̄                           normalized (for rms h̄1)
///   quadrature + 2     ∫ z̄ᵀz̄ dt̄, z̄ = [h̄1; ρu ū]           normalized (ERRATA 14)
///   quadrature + 3     ∫ d̄ᵀd̄ dt̄                           normalized
///
/// The normalized integrals use Sec. VII.B (ERRATA 10): t̄ = t U0/r_g, ū_σ = u_σ r_g/(m_s U0²),
/// ū_ω = u_ω/(m_s U0²) (and d̄ alike), h̄1² = (½ρσ m_s σᵀσ + ½ρω ωᵀI_M ω)/(m_s U0²) + ρη D².

#include <cmath>
#include <limits>

#include "nlhinf/control/hover.hpp"
#include "nlhinf/control/velocity_attitude.hpp"
#include "nlhinf/control/velocity_body_rate.hpp"
#include "nlhinf/core/attitude.hpp"
#include "nlhinf/core/normalization.hpp"
#include "nlhinf/core/rigid_body.hpp"
#include "nlhinf/detail/finite.hpp"

namespace nlhinf::sim {

/// h1² of a mode split into the part that scales with m_s U0² under normalization and the part
/// that is dimensionless (Eq. 37's ρη D²): h1² = kinetic + attitude.
template <class Scalar>
struct PerformanceParts {
  Scalar kinetic{};   ///< ½ρσ m_s σᵀσ + ½ρω ωᵀI_M ω (Eqs. 21, 37, 46b, 50b as the mode has them)
  Scalar attitude{};  ///< ρη D², D = 2 arccos|η| (Eq. 36); 0 for modes without attitude feedback
};

// ---- control laws ----------------------------------------------------------------------------
// A law (the "Law" of ClosedLoop) maps (σ, ω, q) to u = [u_σ; u_ω] and gives the mode's Lyapunov
// function and performance output. Members: Scalar; has_attitude (the loop integrates q);
// has_lyapunov; control(σ, ω, q); lyapunov(σ, ω, q); performance(σ, ω, q); weights().

/// Mode 1 (Sec. IV): u of Eq. (31), E of Eq. (25), h1 of Eq. (21). No attitude state.
template <class ScalarT>
class VelocityBodyRateLaw {
 public:
  using Scalar = ScalarT;
  using Mode = VelocityBodyRateMode<Scalar>;
  static constexpr bool has_attitude = false;
  static constexpr bool has_lyapunov = true;

  VelocityBodyRateLaw() noexcept = default;
  explicit VelocityBodyRateLaw(const Mode& mode) noexcept : mode_(mode) {}

  [[nodiscard]] const Mode& mode() const noexcept { return mode_; }
  [[nodiscard]] const DesignWeights<Scalar>& weights() const noexcept { return mode_.weights(); }

  /// The mode's state x = [σ; ω].
  [[nodiscard]] static typename Mode::State state(const Vector3<Scalar>& sigma, const Vector3<Scalar>& omega) noexcept {
    typename Mode::State x;
    x.template head<3>() = sigma;
    x.template tail<3>() = omega;
    return x;
  }
  /// Eq. (31).
  [[nodiscard]] Vector6<Scalar> control(const Vector3<Scalar>& sigma, const Vector3<Scalar>& omega,
                                        const Quaternion<Scalar>&) const noexcept {
    return mode_.control(state(sigma, omega));
  }
  /// Eq. (25).
  [[nodiscard]] Scalar lyapunov(const Vector3<Scalar>& sigma, const Vector3<Scalar>& omega,
                                const Quaternion<Scalar>&) const noexcept {
    return mode_.lyapunov(state(sigma, omega));
  }
  /// Eq. (21): all of h1² is kinetic.
  [[nodiscard]] PerformanceParts<Scalar> performance(const Vector3<Scalar>& sigma, const Vector3<Scalar>& omega,
                                                     const Quaternion<Scalar>&) const noexcept {
    return {mode_.performance_squared(state(sigma, omega)), Scalar(0)};
  }

 private:
  Mode mode_;
};

namespace detail {
/// a × b of two plain 3-vectors, always inlined: the right-hand side calls it a dozen times and
/// compilers otherwise keep core/cross_product.hpp's generic version out of line (measured 25 %
/// of the right-hand side). Same arithmetic as nlhinf::cross.
template <class Scalar>
EIGEN_ALWAYS_INLINE Vector3<Scalar> cross3(const Vector3<Scalar>& a, const Vector3<Scalar>& b) noexcept {
  return Vector3<Scalar>(a(1) * b(2) - a(2) * b(1), a(2) * b(0) - a(0) * b(2), a(0) * b(1) - a(1) * b(0));
}

/// ½ρσ m_s σᵀσ + ½ρω ωᵀI_M ω (the kinetic part of Eqs. 21, 37).
template <class Scalar>
[[nodiscard]] Scalar kinetic_performance(const MassProperties<Scalar>& body, const DesignWeights<Scalar>& w,
                                         const Vector3<Scalar>& sigma, const Vector3<Scalar>& omega) noexcept {
  return Scalar(0.5) * w.rho_sigma * body.mass() * sigma.squaredNorm() +
         Scalar(0.5) * w.rho_omega * omega.dot(body.inertia() * omega);
}
/// ρη D² with D of Eq. (36).
template <class Scalar>
[[nodiscard]] Scalar attitude_performance(const DesignWeights<Scalar>& w, const Quaternion<Scalar>& q) noexcept {
  const Scalar d = geodesic_distance(q);
  return w.rho_eta * d * d;
}
}  // namespace detail

/// Mode 2 (Sec. V): u of Eq. (45), E of Eq. (39) (ERRATA 1), h1 of Eq. (37). Integrates q.
template <class ScalarT>
class VelocityAttitudeLaw {
 public:
  using Scalar = ScalarT;
  using Mode = VelocityAttitudeMode<Scalar>;
  static constexpr bool has_attitude = true;
  static constexpr bool has_lyapunov = true;

  VelocityAttitudeLaw() noexcept = default;
  explicit VelocityAttitudeLaw(const Mode& mode) noexcept : mode_(mode) {}

  [[nodiscard]] const Mode& mode() const noexcept { return mode_; }
  [[nodiscard]] const DesignWeights<Scalar>& weights() const noexcept { return mode_.weights(); }

  /// Eq. (45).
  [[nodiscard]] Vector6<Scalar> control(const Vector3<Scalar>& sigma, const Vector3<Scalar>& omega,
                                        const Quaternion<Scalar>& q) const noexcept {
    return mode_.control(make_attitude_state(sigma, q, omega));
  }
  /// Eq. (39) corrected (ERRATA 1).
  [[nodiscard]] Scalar lyapunov(const Vector3<Scalar>& sigma, const Vector3<Scalar>& omega,
                                const Quaternion<Scalar>& q) const noexcept {
    return mode_.lyapunov(make_attitude_state(sigma, q, omega));
  }
  /// Eq. (37): kinetic part + ρη D².
  [[nodiscard]] PerformanceParts<Scalar> performance(const Vector3<Scalar>& sigma, const Vector3<Scalar>& omega,
                                                     const Quaternion<Scalar>& q) const noexcept {
    return {detail::kinetic_performance(mode_.body(), mode_.weights(), sigma, omega),
            detail::attitude_performance(mode_.weights(), q)};
  }

 private:
  Mode mode_;
};

/// Mode 3 (Sec. VI), both loops: u = [Eq. (52); Eq. (48)], E = Eq. (51) + Eq. (47),
/// h1² = Eq. (50b) + Eq. (46b). Integrates q.
template <class ScalarT>
class HoverLaw {
 public:
  using Scalar = ScalarT;
  using Mode = HoverMode<Scalar>;
  static constexpr bool has_attitude = true;
  static constexpr bool has_lyapunov = true;

  HoverLaw() noexcept = default;
  explicit HoverLaw(const Mode& mode) noexcept : mode_(mode) {}

  [[nodiscard]] const Mode& mode() const noexcept { return mode_; }
  [[nodiscard]] const DesignWeights<Scalar>& weights() const noexcept { return mode_.velocity_loop().weights(); }

  [[nodiscard]] Vector6<Scalar> control(const Vector3<Scalar>& sigma, const Vector3<Scalar>& omega,
                                        const Quaternion<Scalar>& q) const noexcept {
    return mode_.control(make_attitude_state(sigma, q, omega));
  }
  [[nodiscard]] Scalar lyapunov(const Vector3<Scalar>& sigma, const Vector3<Scalar>& omega,
                                const Quaternion<Scalar>& q) const noexcept {
    return mode_.lyapunov(make_attitude_state(sigma, q, omega));
  }
  [[nodiscard]] PerformanceParts<Scalar> performance(const Vector3<Scalar>& sigma, const Vector3<Scalar>& omega,
                                                     const Quaternion<Scalar>& q) const noexcept {
    return {detail::kinetic_performance(mode_.velocity_loop().body(), weights(), sigma, omega),
            detail::attitude_performance(weights(), q)};
  }

 private:
  Mode mode_;
};

/// Fig. 7 (Sec. VII, "Verification of Decoupling Control in Hovering Mode"): the hover velocity
/// loop alone, u_σ of Eq. (52), u_ω = 0 (the attitude controller disconnected); E of Eq. (51),
/// h1 of Eq. (50b) (ERRATA 5). The uncontrolled attitude is integrated so it can be output.
template <class ScalarT>
class HoverVelocityOnlyLaw {
 public:
  using Scalar = ScalarT;
  using Mode = HoverVelocityLoop<Scalar>;
  static constexpr bool has_attitude = true;
  static constexpr bool has_lyapunov = true;

  HoverVelocityOnlyLaw() noexcept = default;
  explicit HoverVelocityOnlyLaw(const Mode& mode) noexcept : mode_(mode) {}

  [[nodiscard]] const Mode& mode() const noexcept { return mode_; }
  [[nodiscard]] const DesignWeights<Scalar>& weights() const noexcept { return mode_.weights(); }

  [[nodiscard]] Vector6<Scalar> control(const Vector3<Scalar>& sigma, const Vector3<Scalar>&,
                                        const Quaternion<Scalar>&) const noexcept {
    Vector6<Scalar> u;
    u.template head<3>() = mode_.control(sigma);  // Eq. (52)
    u.template tail<3>().setZero();               // attitude loop disconnected (Fig. 7)
    return u;
  }
  [[nodiscard]] Scalar lyapunov(const Vector3<Scalar>& sigma, const Vector3<Scalar>&,
                                const Quaternion<Scalar>&) const noexcept {
    return mode_.lyapunov(sigma);
  }
  [[nodiscard]] PerformanceParts<Scalar> performance(const Vector3<Scalar>& sigma, const Vector3<Scalar>&,
                                                     const Quaternion<Scalar>&) const noexcept {
    return {mode_.performance_squared(sigma), Scalar(0)};
  }

 private:
  Mode mode_;
};

/// No control (u = 0), with h1 of Eq. (21) from the given weights (ρσ, ρω) and no Lyapunov
/// function. For `controller.mode = "open_loop"`. No attitude state.
template <class ScalarT>
class OpenLoopLaw {
 public:
  using Scalar = ScalarT;
  static constexpr bool has_attitude = false;
  static constexpr bool has_lyapunov = false;

  OpenLoopLaw() noexcept = default;
  OpenLoopLaw(const MassProperties<Scalar>& body, const DesignWeights<Scalar>& weights) noexcept
      : body_(body), weights_(weights) {}

  [[nodiscard]] const DesignWeights<Scalar>& weights() const noexcept { return weights_; }

  [[nodiscard]] Vector6<Scalar> control(const Vector3<Scalar>&, const Vector3<Scalar>&,
                                        const Quaternion<Scalar>&) const noexcept {
    return Vector6<Scalar>::Zero();
  }
  /// Not applicable: NaN.
  [[nodiscard]] Scalar lyapunov(const Vector3<Scalar>&, const Vector3<Scalar>&,
                                const Quaternion<Scalar>&) const noexcept {
    return std::numeric_limits<Scalar>::quiet_NaN();
  }
  [[nodiscard]] PerformanceParts<Scalar> performance(const Vector3<Scalar>& sigma, const Vector3<Scalar>& omega,
                                                     const Quaternion<Scalar>&) const noexcept {
    return {detail::kinetic_performance(body_, weights_, sigma, omega), Scalar(0)};
  }

 private:
  MassProperties<Scalar> body_;
  DesignWeights<Scalar> weights_;
};

// ---- gust models -----------------------------------------------------------------------------
// A gust model (the "Gust" of ClosedLoop): state_size, noise_size, State, Noise;
// derivative(xg, n) (the filter with the noise n held); disturbance(body, trim, Σ, Ω, xg) = the
// body-axis [d_σ; d_ω] it exerts; has_gust_velocities and gust_velocities(xg) = [Δσ; Δω];
// noise_variance() of each held noise sample. The Dryden and Gauss–Markov models are in
// sim/gust_models.hpp.

/// No gust: no states, no noise, d = 0.
template <class ScalarT>
class NoGust {
 public:
  using Scalar = ScalarT;
  static constexpr int state_size = 0;
  static constexpr int noise_size = 0;
  static constexpr bool has_gust_velocities = false;
  using State = Vector<Scalar, 0>;
  using Noise = Vector<Scalar, 0>;

  [[nodiscard]] State derivative(const State&, const Noise&) const noexcept { return State(); }
  [[nodiscard]] Vector6<Scalar> disturbance(const MassProperties<Scalar>&, const Trim<Scalar>&, const Vector3<Scalar>&,
                                            const Vector3<Scalar>&, const State&) const noexcept {
    return Vector6<Scalar>::Zero();
  }
  [[nodiscard]] Vector6<Scalar> gust_velocities(const State&) const noexcept { return Vector6<Scalar>::Zero(); }
  [[nodiscard]] Scalar noise_variance() const noexcept { return Scalar(0); }
};

// ---- the closed loop -------------------------------------------------------------------------

/// h1 at one instant, physical and normalized (what metrics need, without a whole LoopSample).
template <class Scalar>
struct PerformanceSample {
  Scalar h1{};      ///< h1 (physical)
  Scalar h1_bar{};  ///< h̄1 (normalized)
};

/// What the loop looks like at one instant: everything the `run` CSV prints, plus the normalized
/// values the metrics and the dissipation inequality need.
template <class Scalar>
struct LoopSample {
  Vector3<Scalar> sigma, omega;  ///< σ, ω (physical)
  Quaternion<Scalar> attitude;   ///< q as integrated (identity when the law has no attitude)
  Vector6<Scalar> control;       ///< u = [u_σ; u_ω] (physical)
  Vector6<Scalar> disturbance;   ///< d = [d_σ; d_ω] (physical)
  Vector6<Scalar> gust;          ///< [Δσ; Δω] (NaN when the gust model has no gust velocities)
  Scalar h1{};                   ///< h1 (physical)
  Scalar h1_bar{};               ///< h̄1 (normalized)
  Scalar lyapunov{};             ///< E (physical gains and state; NaN without a Lyapunov function)
  Scalar lyapunov_bar{};         ///< Ē: E of the normalized problem at the normalized state
  Vector<Scalar, 4> integrals;   ///< [∫h1² dt, ∫h̄1² dt̄, ∫z̄ᵀz̄ dt̄, ∫d̄ᵀd̄ dt̄] from t = 0
};

/// The closed loop ẋ = f(x, n) for the held gust noise n (see the file comment for x).
///
/// The vehicle is Eq. (14) about the trim (core/rigid_body.hpp) with u + d; the law gives u (or
/// u = 0 for the open-loop twin, `uncontrolled()`); the gust model gives d from its states and
/// the vehicle's total Σ = Σ0 + σ, Ω = Ω0 + ω. The attitude follows Eq. (34) with the total rate
/// Ω (laws with attitude need Ω0 = 0, so Ω = ω).
template <class Law, class Gust>
class ClosedLoop {
 public:
  using Scalar = typename Law::Scalar;
  using LawType = Law;
  using GustType = Gust;
  static constexpr int attitude_size = Law::has_attitude ? 4 : 0;
  static constexpr int gust_size = Gust::state_size;
  static constexpr int quadrature_size = 4;
  static constexpr int sigma_index = 0;
  static constexpr int omega_index = 3;
  static constexpr int attitude_index = 6;
  static constexpr int gust_index = 6 + attitude_size;
  static constexpr int quadrature_index = gust_index + gust_size;
  static constexpr int size = quadrature_index + quadrature_size;
  using State = Vector<Scalar, size>;
  using Noise = typename Gust::Noise;
  using GustState = typename Gust::State;
  using Sample = LoopSample<Scalar>;

  ClosedLoop() noexcept = default;

  /// `law` in physical units; `normalized_law` the same law for the normalized problem of
  /// `normalization` (Sec. VII.B: m̄ = 1, Ī_M, Σ̄0, Ω̄0 and the barred gains), used for Ē only.
  ClosedLoop(const MassProperties<Scalar>& body, const Trim<Scalar>& trim, const Law& law, const Law& normalized_law,
             const Normalization<Scalar>& normalization, const Gust& gust) noexcept
      : body_(body), trim_(trim), law_(law), normalized_law_(normalized_law), normalization_(normalization),
        gust_(gust) {
    const Scalar one(1);
    inverse_time_ = one / normalization.time();
    inverse_force_ = one / normalization.force();
    inverse_moment_ = one / normalization.moment();
    inverse_energy_ = one / (normalization.mass() * normalization.speed() * normalization.speed());
    rho_u_squared_ = law.weights().rho_u * law.weights().rho_u;
    inverse_mass_ = one / body.mass();
    trim_moment_ = trim_moment(body, trim);  // u_Ω0 = Ω0 × I_M Ω0 (below Eq. 13)
  }

  [[nodiscard]] const MassProperties<Scalar>& body() const noexcept { return body_; }
  [[nodiscard]] const Trim<Scalar>& trim() const noexcept { return trim_; }
  [[nodiscard]] const Law& law() const noexcept { return law_; }
  [[nodiscard]] const Law& normalized_law() const noexcept { return normalized_law_; }
  [[nodiscard]] const Normalization<Scalar>& normalization() const noexcept { return normalization_; }
  [[nodiscard]] const Gust& gust() const noexcept { return gust_; }
  /// False for the open-loop twin (u = 0).
  [[nodiscard]] bool controlled() const noexcept { return controlled_; }

  /// The same loop with u = 0 (the open-loop twin of the metrics): same vehicle, gust model and
  /// performance output; E is still the law's.
  [[nodiscard]] ClosedLoop uncontrolled() const noexcept {
    ClosedLoop twin = *this;
    twin.controlled_ = false;
    return twin;
  }

  /// x(0): σ(0), ω(0), q(0) (ignored without attitude), gust filters and integrals at zero.
  [[nodiscard]] State initial_state(const Vector3<Scalar>& sigma, const Vector3<Scalar>& omega,
                                    const Quaternion<Scalar>& q) const noexcept {
    State x = State::Zero();
    x.template segment<3>(sigma_index) = sigma;
    x.template segment<3>(omega_index) = omega;
    if constexpr (Law::has_attitude) x.template segment<4>(attitude_index) = q;
    return x;
  }

  /// q of the state (identity for a law without attitude).
  [[nodiscard]] static Quaternion<Scalar> attitude(const State& x) noexcept {
    if constexpr (Law::has_attitude) {
      return x.template segment<4>(attitude_index);
    } else {
      (void)x;
      return identity_quaternion<Scalar>();
    }
  }

  /// Rescales q to unit norm (integration drifts it by about the tolerance). The simulation does
  /// this at every hold boundary only (docs/simulation.md); a zero or non-finite q is left alone.
  static void normalize_attitude(State& x) noexcept {
    if constexpr (Law::has_attitude) {
      const auto r = normalize_quaternion(Quaternion<Scalar>(x.template segment<4>(attitude_index)));
      if (r.ok()) x.template segment<4>(attitude_index) = r.value;
    } else {
      (void)x;
    }
  }

  /// u at x: the law's, or 0 for the open-loop twin.
  [[nodiscard]] Vector6<Scalar> control(const State& x) const noexcept {
    if (!controlled_) return Vector6<Scalar>::Zero();
    return law_.control(x.template segment<3>(sigma_index), x.template segment<3>(omega_index), attitude(x));
  }

  /// d at x: the gust model's body-axis force and moment (zero without a gust).
  [[nodiscard]] Vector6<Scalar> disturbance(const State& x) const noexcept {
    return gust_.disturbance(body_, trim_, trim_.velocity + x.template segment<3>(sigma_index),
                             trim_.body_rate + x.template segment<3>(omega_index), gust_state(x));
  }

  /// ẋ = f(x, n), the gust noise n held.
  [[nodiscard]] State derivative(const State& x, const Noise& n) const noexcept { return derivative_rows<true>(x, n); }

  /// ẋ without the gust filter's rows (left zero): for exponential_rk4, whose stages need the
  /// gust rows only once per step (they are B n, the same at every stage).
  [[nodiscard]] State derivative_without_gust_rows(const State& x, const Noise& n) const noexcept {
    return derivative_rows<false>(x, n);
  }

  /// ẋ, with or without the gust filter's rows.
  template <bool with_gust_rows>
  [[nodiscard]] State derivative_rows(const State& x, const Noise& n) const noexcept {
    const Vector3<Scalar> sigma = x.template segment<3>(sigma_index);
    const Vector3<Scalar> omega = x.template segment<3>(omega_index);
    const Quaternion<Scalar> q = attitude(x);
    const GustState xg = gust_state(x);
    const Vector3<Scalar> total_rate = trim_.body_rate + omega;
    Vector6<Scalar> u = Vector6<Scalar>::Zero();
    if (controlled_) u = law_.control(sigma, omega, q);
    const Vector6<Scalar> d = gust_.disturbance(body_, trim_, trim_.velocity + sigma, total_rate, xg);
    const Vector6<Scalar> ud = u + d;
    // Eq. (14), regrouped with Ω = Ω0 + ω (the test "ClosedLoop: Eq. (14) regrouped equals the
    // core's perturbation_dynamics" pins it to rounding):
    //   dσ/dt = −Ω × σ − ω × Σ0 + (u_σ + d_σ)/m_s,
    //   dω/dt = I_M⁻¹ [u_ω + d_ω − Ω × I_M Ω + Ω0 × I_M Ω0].
    State dx;
    dx.template segment<3>(sigma_index) = ud.template head<3>() * inverse_mass_ - detail::cross3(total_rate, sigma) -
                                          detail::cross3(omega, trim_.velocity);
    const Vector3<Scalar> angular_momentum = body_.inertia().lazyProduct(total_rate);
    const Vector3<Scalar> moment =
        Vector3<Scalar>(ud.template tail<3>()) - detail::cross3(total_rate, angular_momentum) + trim_moment_;
    dx.template segment<3>(omega_index) = body_.inertia_inverse().lazyProduct(moment);
    if constexpr (Law::has_attitude)
      dx.template segment<4>(attitude_index) = quaternion_rate(q, total_rate);  // Eq. (34)
    if constexpr (gust_size > 0) {
      if constexpr (with_gust_rows) {
        dx.template segment<gust_size>(gust_index) = gust_.derivative(xg, n);
      } else {
        (void)n;
        dx.template segment<gust_size>(gust_index).setZero();
      }
    }
    const PerformanceParts<Scalar> h = law_.performance(sigma, omega, q);
    const Scalar h1_bar_squared = h.kinetic * inverse_energy_ + h.attitude;
    const Scalar u_bar_squared =
        (u.template head<3>() * inverse_force_).squaredNorm() + (u.template tail<3>() * inverse_moment_).squaredNorm();
    const Scalar d_bar_squared =
        (d.template head<3>() * inverse_force_).squaredNorm() + (d.template tail<3>() * inverse_moment_).squaredNorm();
    dx(quadrature_index + 0) = h.kinetic + h.attitude;                                             // h1²
    dx(quadrature_index + 1) = h1_bar_squared * inverse_time_;                                     // dt̄ = dt U0/r_g
    dx(quadrature_index + 2) = (h1_bar_squared + rho_u_squared_ * u_bar_squared) * inverse_time_;  // z̄ᵀz̄
    dx(quadrature_index + 3) = d_bar_squared * inverse_time_;                                      // d̄ᵀd̄
    return dx;
  }

  /// h1 and h̄1 at x (as sample() gives them).
  [[nodiscard]] PerformanceSample<Scalar> performance(const State& x) const noexcept {
    using std::sqrt;
    const PerformanceParts<Scalar> h =
        law_.performance(x.template segment<3>(sigma_index), x.template segment<3>(omega_index), attitude(x));
    return {sqrt(h.kinetic + h.attitude), sqrt(h.kinetic * inverse_energy_ + h.attitude)};
  }

  /// The loop at state x: u, d, gust velocities, h1, h̄1, E, Ē and the integrals.
  [[nodiscard]] Sample sample(const State& x) const noexcept {
    Sample s;
    s.sigma = x.template segment<3>(sigma_index);
    s.omega = x.template segment<3>(omega_index);
    s.attitude = attitude(x);
    s.control = control(x);
    const GustState xg = gust_state(x);
    s.disturbance = gust_.disturbance(body_, trim_, trim_.velocity + s.sigma, trim_.body_rate + s.omega, xg);
    if constexpr (Gust::has_gust_velocities) {
      s.gust = gust_.gust_velocities(xg);
    } else {
      s.gust.setConstant(std::numeric_limits<Scalar>::quiet_NaN());
    }
    using std::sqrt;
    const PerformanceParts<Scalar> h = law_.performance(s.sigma, s.omega, s.attitude);
    s.h1 = sqrt(h.kinetic + h.attitude);
    s.h1_bar = sqrt(h.kinetic * inverse_energy_ + h.attitude);
    s.lyapunov = law_.lyapunov(s.sigma, s.omega, s.attitude);
    const Vector3<Scalar> sigma_bar = s.sigma / normalization_.velocity();
    const Vector3<Scalar> omega_bar = s.omega / normalization_.rate();
    s.lyapunov_bar = normalized_law_.lyapunov(sigma_bar, omega_bar, s.attitude);
    s.integrals = x.template segment<quadrature_size>(quadrature_index);
    return s;
  }

  /// The gust filter's part of x.
  [[nodiscard]] static GustState gust_state(const State& x) noexcept {
    if constexpr (gust_size > 0) {
      return x.template segment<gust_size>(gust_index);
    } else {
      (void)x;
      return GustState();
    }
  }

 private:
  MassProperties<Scalar> body_;
  Trim<Scalar> trim_;
  Law law_;
  Law normalized_law_;
  Normalization<Scalar> normalization_;
  Gust gust_;
  bool controlled_ = true;
  Scalar inverse_time_ = Scalar(1);
  Scalar inverse_force_ = Scalar(1);
  Scalar inverse_moment_ = Scalar(1);
  Scalar inverse_energy_ = Scalar(1);
  Scalar rho_u_squared_ = Scalar(1);
  Scalar inverse_mass_ = Scalar(1);
  Vector3<Scalar> trim_moment_ = Vector3<Scalar>::Zero();
};

}  // namespace nlhinf::sim
