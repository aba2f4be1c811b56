#pragma once
/// @file
/// Mode 3, nonlinear H∞ hovering control (Sec. VI): Σ0 = Ω0 = 0. The attitude loop (Eqs. 46-49)
/// and the velocity loop (Eqs. 50-53) are designed and usable separately; HoverMode closes both on
/// the full 6-DOF state, HoverVelocityOnlyMode (control/hover_velocity_only.hpp) the velocity loop
/// alone (the paper's Fig. 7).

#include <algorithm>
#include <cmath>
#include <limits>

#include "nlhinf/control/attitude_state.hpp"
#include "nlhinf/control/gain_bounds.hpp"
#include "nlhinf/control/mode.hpp"
#include "nlhinf/core/certificate.hpp"
#include "nlhinf/core/constants.hpp"
#include "nlhinf/core/hjpdi.hpp"

namespace nlhinf {

/// Hovering attitude loop, Sec. VI.A: state x = [ε; η; ω] ∈ R⁷ (Eq. 46a), control and
/// disturbance the moments u_ω, d_ω. Uses Cω and Cωε (Cσ is not read).
template <class Scalar>
class HoverAttitudeLoop : public ModeData<Scalar> {
 public:
  using State = Vector<Scalar, 7>;  ///< [ε; η; ω]
  using Control = Vector3<Scalar>;
  using Disturbance = Vector3<Scalar>;
  using InputMatrix = Matrix<Scalar, 7, 3>;
  using CertificateMatrix = Matrix6<Scalar>;  ///< on [ε; ω]
  static constexpr GainSet gains_used{false, true, true};

  /// Validates the weights and Cω, Cωε > 0.
  [[nodiscard]] static Result<HoverAttitudeLoop> create(const MassProperties<Scalar>& body,
                                                        const DesignWeights<Scalar>& weights,
                                                        const ControlGains<Scalar>& gains) noexcept {
    Status s = validate(weights);
    if (s == Status::ok) s = validate(gains, gains_used);
    if (s != Status::ok) return s;
    return HoverAttitudeLoop(body, Trim<Scalar>{}, weights, gains);
  }

  /// x = [ε; η; ω] from the quaternion q = [η; ε] and ω.
  [[nodiscard]] static State make_state(const Quaternion<Scalar>& q, const Vector3<Scalar>& omega) noexcept {
    State x;  // segment assignments: see attitude_state
    x.template head<3>() = q.template tail<3>();
    x(3) = q(0);
    x.template tail<3>() = omega;
    return x;
  }
  /// q = [η; ε] of x.
  [[nodiscard]] static Quaternion<Scalar> attitude(const State& x) noexcept {
    return Quaternion<Scalar>(x(3), x(0), x(1), x(2));
  }

  /// Cη of Eq. (41).
  [[nodiscard]] Scalar c_eta() const noexcept { return attitude_gain_eta(gains(), weights()); }

  /// Eq. (47): E = ½ Cω ωᵀI_M ω + Cωε ωᵀI_M ε + 2Cη(1 − η).
  [[nodiscard]] Scalar lyapunov(const State& x) const noexcept {
    const Vector3<Scalar> e = x.template head<3>(), w = x.template tail<3>();
    const Vector3<Scalar> iw = body().inertia() * w;
    return Scalar(0.5) * gains().c_omega * w.dot(iw) + gains().c_omega_eps * iw.dot(e) +
           Scalar(2) * c_eta() * (Scalar(1) - x(3));
  }

  /// ∂E/∂x = [Cωε I_M ω; −2Cη; Cω I_M ω + Cωε I_M ε].
  [[nodiscard]] State lyapunov_gradient(const State& x) const noexcept {
    const Vector3<Scalar> e = x.template head<3>(), w = x.template tail<3>();
    State g;
    g.template head<3>() = gains().c_omega_eps * (body().inertia() * w);
    g(3) = -Scalar(2) * c_eta();
    g.template tail<3>() = body().inertia() * (gains().c_omega * w + gains().c_omega_eps * e);
    return g;
  }

  /// Eq. (48): u_ω = −(1/ρu²)(Cω ω + Cωε ε).
  [[nodiscard]] EIGEN_ALWAYS_INLINE Control control(const State& x) const noexcept {
    return -this->inverse_rho_u_squared() *
           (gains().c_omega * x.template tail<3>() + gains().c_omega_eps * x.template head<3>());
  }

  /// h1ᵀh1 of Eq. (46b): ½ ρω ωᵀI_M ω (kinetic) + ρη D², D = 2 arccos|η| (attitude).
  [[nodiscard]] EIGEN_ALWAYS_INLINE PerformanceParts<Scalar> performance(const State& x) const noexcept {
    return {rate_performance(body(), weights(), Vector3<Scalar>(x.template tail<3>())),
            attitude_performance(weights(), attitude(x))};
  }

  /// f(x) of Eq. (46a): [½ηω + ½S(ε)ω; −½εᵀω; −I_M⁻¹S(ω)I_M ω] (Eq. 34, and Eq. 14 at hover).
  [[nodiscard]] State drift(const State& x) const noexcept { return dynamics(x, Control::Zero(), Disturbance::Zero()); }

  /// g1 = g2 of Eq. (46a): [0; 0; I_M⁻¹].
  [[nodiscard]] InputMatrix input_matrix() const noexcept {
    InputMatrix g = InputMatrix::Zero();
    g.template bottomRows<3>() = body().inertia_inverse();
    return g;
  }

  /// Eq. (46a): dx/dt = f(x) + g1 d_ω + g2 u_ω.
  [[nodiscard]] State dynamics(const State& x, const Control& u, const Disturbance& d) const noexcept {
    const Vector3<Scalar> w = x.template tail<3>();
    const Quaternion<Scalar> dq = quaternion_rate(attitude(x), w);  // Eq. (34)
    const RigidBodyRates<Scalar> r =
        perturbation_dynamics(body(), trim(), Vector3<Scalar>(Vector3<Scalar>::Zero()), w,
                              Vector3<Scalar>(Vector3<Scalar>::Zero()), Vector3<Scalar>(u + d));
    State dx;
    dx.template head<3>() = dq.template tail<3>();
    dx(3) = dq(0);
    dx.template tail<3>() = r.body_rate;
    return dx;
  }

  /// Left-hand side of this loop's HJPDI (Eq. 5 with Eqs. 46, 47) at x.
  [[nodiscard]] Scalar hjpdi(const State& x) const noexcept {
    const InputMatrix g = input_matrix();
    return hjpdi_left_hand_side<Scalar, 7, 3>(lyapunov_gradient(x), drift(x), g, g, performance(x).squared(),
                                              weights());
  }

  /// diag(A22, A33) of Eq. (42) on [ε; ω]: the attitude part of Eq. (42), which Eq. (49) makes ≺ 0.
  [[nodiscard]] CertificateMatrix certificate_matrix() const noexcept {
    const Scalar kappa = weights().hjpdi_coefficient();
    const Scalar pi = Constants<Scalar>::pi();
    const ControlGains<Scalar>& g = gains();
    CertificateMatrix a = CertificateMatrix::Zero();
    a.template topLeftCorner<3, 3>().diagonal().setConstant(Scalar(0.5) * g.c_omega_eps * g.c_omega_eps * kappa +
                                                            Scalar(0.5) * weights().rho_eta * pi * pi);
    a.template bottomRightCorner<3, 3>().diagonal().setConstant(
        Scalar(0.5) * g.c_omega * g.c_omega * kappa +
        (Scalar(1.5) * g.c_omega_eps + Scalar(0.25) * weights().rho_omega) * body().inertia_norm());
    return a;
  }
  /// λmax = max(A22, A33): both blocks are multiples of I3.
  [[nodiscard]] Certificate<Scalar, 6> certificate() const noexcept {
    using std::max;
    const CertificateMatrix a = certificate_matrix();
    return Certificate<Scalar, 6>{a, max(a(0, 0), a(3, 3))};
  }
  [[nodiscard]] SchurComplementTest<Scalar> schur_test() const noexcept {
    return schur_complement_test<3>(certificate_matrix());
  }

  /// Eq. (49), first part (= Eq. 43a): Cωε > sqrt(ρη π² ρu² γ² / (γ² − ρu²)).
  [[nodiscard]] static Scalar c_omega_eps_bound(const DesignWeights<Scalar>& w) noexcept {
    return attitude_gain_bound(w);
  }

  /// Eq. (49) corrected (ERRATA 4, ‖I_M‖ inside the root; Eq. 43c with Σ0 = 0):
  ///   Cω > sqrt( γ²ρu² (3Cωε + ρω/2) ‖I_M‖ / (γ² − ρu²) ).
  [[nodiscard]] static Scalar c_omega_bound(const MassProperties<Scalar>& body, const DesignWeights<Scalar>& w,
                                            Scalar c_omega_eps) noexcept {
    using std::sqrt;
    if (!(w.gamma > w.rho_u)) return std::numeric_limits<Scalar>::infinity();
    return sqrt(w.bound_factor() * (Scalar(3) * c_omega_eps + w.rho_omega / Scalar(2)) * body.inertia_norm());
  }

  using ModeData<Scalar>::body;
  using ModeData<Scalar>::trim;
  using ModeData<Scalar>::weights;
  using ModeData<Scalar>::gains;

 private:
  using ModeData<Scalar>::ModeData;
};

/// Hovering velocity loop, Sec. VI.B: state σ, control and disturbance the forces u_σ, d_σ. The
/// body rate ω enters the dynamics (Eq. 50a) as an external signal. Uses Cσ only.
template <class Scalar>
class HoverVelocityLoop : public ModeData<Scalar> {
 public:
  using State = Vector3<Scalar>;  ///< σ
  using Control = Vector3<Scalar>;
  using Disturbance = Vector3<Scalar>;
  using InputMatrix = Matrix3<Scalar>;
  using CertificateMatrix = Matrix3<Scalar>;
  static constexpr GainSet gains_used{true, false, false};

  /// Validates the weights and Cσ > 0.
  [[nodiscard]] static Result<HoverVelocityLoop> create(const MassProperties<Scalar>& body,
                                                        const DesignWeights<Scalar>& weights,
                                                        const ControlGains<Scalar>& gains) noexcept {
    Status s = validate(weights);
    if (s == Status::ok) s = validate(gains, gains_used);
    if (s != Status::ok) return s;
    return HoverVelocityLoop(body, Trim<Scalar>{}, weights, gains);
  }

  /// Eq. (51): E = ½ Cσ m_s σᵀσ.
  [[nodiscard]] Scalar lyapunov(const State& sigma) const noexcept {
    return Scalar(0.5) * gains().c_sigma * body().mass() * sigma.squaredNorm();
  }
  /// ∂E/∂σ = Cσ m_s σ.
  [[nodiscard]] State lyapunov_gradient(const State& sigma) const noexcept {
    return gains().c_sigma * body().mass() * sigma;
  }
  /// Eq. (52) (ERRATA 2: ρ_v is ρu): u_σ = −(1/ρu²) Cσ σ.
  [[nodiscard]] EIGEN_ALWAYS_INLINE Control control(const State& sigma) const noexcept {
    return -this->inverse_rho_u_squared() * gains().c_sigma * sigma;
  }
  /// h1ᵀh1 of Eq. (50b) corrected (ERRATA 5: h1 = (½ ρσ m_s σᵀσ)^½): all of it kinetic.
  [[nodiscard]] EIGEN_ALWAYS_INLINE PerformanceParts<Scalar> performance(const State& sigma) const noexcept {
    return {velocity_performance(body(), weights(), sigma), Scalar(0)};
  }
  /// f of Eq. (50a): −S(ω)σ, with ω the current body rate (Eq. 14 at hover).
  [[nodiscard]] State drift(const State& sigma, const Vector3<Scalar>& omega) const noexcept {
    return dynamics(sigma, omega, Control::Zero(), Disturbance::Zero());
  }
  /// g1 = g2 = m_s⁻¹ I3 (Eq. 50a).
  [[nodiscard]] InputMatrix input_matrix() const noexcept { return InputMatrix::Identity() / body().mass(); }
  /// Eq. (50a): dσ/dt = −S(ω)σ + m_s⁻¹ d_σ + m_s⁻¹ u_σ.
  [[nodiscard]] State dynamics(const State& sigma, const Vector3<Scalar>& omega, const Control& u,
                               const Disturbance& d) const noexcept {
    return perturbation_dynamics(body(), trim(), sigma, omega, Vector3<Scalar>(u + d),
                                 Vector3<Scalar>(Vector3<Scalar>::Zero()))
        .velocity;
  }

  /// Left-hand side of this loop's HJPDI (Eq. 5 with Eqs. 50, 51) at σ, for body rate ω; the
  /// coupling term Cσ m_s σᵀ[−S(ω)σ] vanishes (Sec. VI.B), so the value does not depend on ω.
  [[nodiscard]] Scalar hjpdi(const State& sigma, const Vector3<Scalar>& omega) const noexcept {
    const InputMatrix g = input_matrix();
    return hjpdi_left_hand_side<Scalar, 3, 3>(lyapunov_gradient(sigma), drift(sigma, omega), g, g,
                                              performance(sigma).squared(), weights());
  }

  /// The loop's certificate: [½(γ⁻² − ρu⁻²)Cσ² + ¼ m_s ρσ] I3 (A11 of Eq. 42); the HJPDI equals σᵀ M σ.
  [[nodiscard]] CertificateMatrix certificate_matrix() const noexcept {
    return (Scalar(0.5) * weights().hjpdi_coefficient() * gains().c_sigma * gains().c_sigma +
            Scalar(0.25) * body().mass() * weights().rho_sigma) *
           CertificateMatrix::Identity();
  }
  /// λmax: the matrix is a multiple of I3.
  [[nodiscard]] Certificate<Scalar, 3> certificate() const noexcept {
    const CertificateMatrix a = certificate_matrix();
    return Certificate<Scalar, 3>{a, a(0, 0)};
  }

  /// λmax as its one group: a = ¼ m_s ρσ − k Cσ², k = ½(ρu⁻² − γ⁻²), with ∂a/∂Cσ = −2k Cσ.
  [[nodiscard]] CertificateGroups<Scalar> certificate_groups() const noexcept {
    CertificateGroups<Scalar> g;
    const Scalar k = Scalar(-0.5) * weights().hjpdi_coefficient();
    const Scalar cs = gains().c_sigma;
    g.add(Scalar(0.25) * body().mass() * weights().rho_sigma - k * cs * cs, Scalar(-2) * k * cs, Scalar(0), Scalar(0));
    return g;
  }

  /// Eq. (53): Cσ > sqrt(m_s ρσ ρu² γ² / (2(γ² − ρu²))).
  [[nodiscard]] static Scalar c_sigma_bound(const MassProperties<Scalar>& body,
                                            const DesignWeights<Scalar>& w) noexcept {
    return velocity_gain_bound(body, w);
  }

  using ModeData<Scalar>::body;
  using ModeData<Scalar>::trim;
  using ModeData<Scalar>::weights;
  using ModeData<Scalar>::gains;

 private:
  using ModeData<Scalar>::ModeData;
};

template <class Scalar>
class HoverMode;

template <class Scalar>
struct ModeProperties<HoverMode<Scalar>> {
  static constexpr const char* name = "hover";
  static constexpr const char* law = "Eqs. (52) and (48)";
  static constexpr const char* certificate_name = "A of Eq. (42) with Sigma0 = 0";
  static constexpr bool has_attitude = true;
  static constexpr bool has_lyapunov = true;
  static constexpr bool has_certificate = true;
  static constexpr GainSet gains{true, true, true};
  static constexpr TrimRequirement trim = TrimRequirement::hover;
  static constexpr int state_size = 10;
  static constexpr int certificate_size = 9;
};

/// Both hover loops closed on the full 6-DOF state x = [σ; ε; η; ω] (layout of Eq. 35, Σ0 = Ω0 = 0).
/// The paper notes (end of Sec. VI) that this equals the velocity + attitude law with Σ0 = 0.
template <class Scalar>
class HoverMode {
 public:
  using Properties = ModeProperties<HoverMode>;
  using State = Vector<Scalar, 10>;
  using Control = Vector6<Scalar>;
  using Disturbance = Vector6<Scalar>;
  using InputMatrix = Matrix<Scalar, 10, 6>;
  using CertificateMatrix = Matrix<Scalar, 9, 9>;  ///< on [σ; ε; ω]

  /// Validates Σ0 = Ω0 = 0 (Sec. III.C: trim_not_hover), the weights and Cσ, Cω, Cωε > 0.
  [[nodiscard]] static Result<HoverMode> create(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                                const DesignWeights<Scalar>& weights,
                                                const ControlGains<Scalar>& gains) noexcept {
    if (const Status s = validate_mode_inputs<HoverMode>(trim, weights, gains); s != Status::ok) return s;
    return HoverMode(HoverVelocityLoop<Scalar>::create(body, weights, gains).value(),
                     HoverAttitudeLoop<Scalar>::create(body, weights, gains).value());
  }

  [[nodiscard]] static State state(const Deviation<Scalar>& d) noexcept { return attitude_state(d); }
  [[nodiscard]] static Deviation<Scalar> deviation(const State& x) noexcept { return attitude_state_deviation(x); }
  [[nodiscard]] static Vector<Scalar, 9> certificate_coordinates(const State& x) noexcept {
    return attitude_certificate_coordinates(x);
  }

  [[nodiscard]] const MassProperties<Scalar>& body() const noexcept { return velocity_.body(); }
  [[nodiscard]] const Trim<Scalar>& trim() const noexcept { return velocity_.trim(); }
  [[nodiscard]] const DesignWeights<Scalar>& weights() const noexcept { return velocity_.weights(); }
  [[nodiscard]] const ControlGains<Scalar>& gains() const noexcept { return velocity_.gains(); }
  [[nodiscard]] const HoverVelocityLoop<Scalar>& velocity_loop() const noexcept { return velocity_; }
  [[nodiscard]] const HoverAttitudeLoop<Scalar>& attitude_loop() const noexcept { return attitude_; }

  /// Eq. (51) + Eq. (47).
  [[nodiscard]] Scalar lyapunov(const State& x) const noexcept {
    return velocity_.lyapunov(x.template head<3>()) + attitude_.lyapunov(x.template tail<7>());
  }
  /// ∂E/∂x = [Cσ m_s σ; Cωε I_M ω; −2Cη; Cω I_M ω + Cωε I_M ε].
  [[nodiscard]] State lyapunov_gradient(const State& x) const noexcept {
    State g;
    g.template head<3>() = velocity_.lyapunov_gradient(x.template head<3>());
    g.template tail<7>() = attitude_.lyapunov_gradient(x.template tail<7>());
    return g;
  }
  /// [Eq. (52); Eq. (48)].
  [[nodiscard]] EIGEN_ALWAYS_INLINE Control control(const State& x) const noexcept {
    Control u;
    u.template head<3>() = velocity_.control(x.template head<3>());
    u.template tail<3>() = attitude_.control(x.template tail<7>());
    return u;
  }
  /// h1ᵀh1 of Eq. (37) with both loops: Eq. (50b) + Eq. (46b).
  [[nodiscard]] EIGEN_ALWAYS_INLINE PerformanceParts<Scalar> performance(const State& x) const noexcept {
    return velocity_.performance(x.template head<3>()) + attitude_.performance(x.template tail<7>());
  }
  /// f(x) of Eq. (35) with Σ0 = 0: [Eq. (50a) drift; Eq. (46a) drift].
  [[nodiscard]] State drift(const State& x) const noexcept {
    return attitude_state_dynamics(body(), trim(), x, Vector6<Scalar>(Vector6<Scalar>::Zero()));
  }
  /// g1 = g2 of Eq. (35).
  [[nodiscard]] InputMatrix input_matrix() const noexcept {
    InputMatrix g = InputMatrix::Zero();
    g.template block<3, 3>(0, 0) = velocity_.input_matrix();
    g.template block<3, 3>(7, 3) = body().inertia_inverse();
    return g;
  }
  /// Eq. (35) with Σ0 = 0: dx/dt = f(x) + g1 d + g2 u.
  [[nodiscard]] State dynamics(const State& x, const Control& u, const Disturbance& d) const noexcept {
    return attitude_state_dynamics(body(), trim(), x, Vector6<Scalar>(u + d));
  }
  /// Full HJPDI left-hand side (Eq. 38 with Σ0 = 0) = the sum of the two loops' left-hand sides.
  [[nodiscard]] Scalar hjpdi(const State& x) const noexcept {
    return velocity_.hjpdi(x.template head<3>(), x.template tail<3>()) + attitude_.hjpdi(x.template tail<7>());
  }
  /// Eq. (42) with Σ0 = 0: diag(velocity-loop certificate, attitude-loop certificate).
  [[nodiscard]] CertificateMatrix certificate_matrix() const noexcept {
    CertificateMatrix a = CertificateMatrix::Zero();
    a.template topLeftCorner<3, 3>() = velocity_.certificate_matrix();
    const Matrix6<Scalar> att = attitude_.certificate_matrix();
    a.template block<3, 3>(3, 3) = att.template topLeftCorner<3, 3>();
    a.template block<3, 3>(6, 6) = att.template bottomRightCorner<3, 3>();
    return a;
  }
  /// λmax of the block-diagonal Eq. (42) with Σ0 = 0, taken block by block (each block is a
  /// multiple of I3, so this is exact whatever the blocks' relative scales).
  [[nodiscard]] Certificate<Scalar, 9> certificate() const noexcept {
    using std::max;
    const Scalar lambda = max(velocity_.certificate().lambda_max, attitude_.certificate().lambda_max);
    return Certificate<Scalar, 9>{certificate_matrix(), lambda};
  }
  /// λmax as its groups (for the designs): the velocity loop's a = ¼ m_s ρσ − k Cσ², the attitude
  /// loop's e = ½ ρη π² − k Cωε² and c = (3/2 Cωε + ¼ ρω)‖I_M‖ − k Cω² (k = ½(ρu⁻² − γ⁻²)); the
  /// loops share no gain.
  [[nodiscard]] CertificateGroups<Scalar> certificate_groups() const noexcept {
    CertificateGroups<Scalar> g = velocity_.certificate_groups();
    const Scalar k = Scalar(-0.5) * weights().hjpdi_coefficient();
    const Scalar pi = Constants<Scalar>::pi();
    const Scalar cw = gains().c_omega, ce = gains().c_omega_eps, n = body().inertia_norm();
    g.add(Scalar(0.5) * weights().rho_eta * pi * pi - k * ce * ce, Scalar(0), Scalar(0), Scalar(-2) * k * ce);
    g.add((Scalar(1.5) * ce + Scalar(0.25) * weights().rho_omega) * n - k * cw * cw, Scalar(0), Scalar(-2) * k * cw,
          Scalar(1.5) * n);
    return g;
  }

  /// Eq. (10) with the [σ; ε] block leading.
  [[nodiscard]] SchurComplementTest<Scalar> schur_test() const noexcept {
    return schur_complement_test<6>(certificate_matrix());
  }

  /// The least rate gain of any certified design at these γ and ρu: 0. With Σ0 = 0 nothing couples
  /// the loops; the attitude loop's c = (3/2 Cωε + ¼ρω)‖I_M‖ − kCω² < 0 holds for any Cω > 0 as
  /// Cωε, ρω → 0 (docs/gain-design.md#the-price-of-the-certificate). NaN when γ ≤ ρu.
  [[nodiscard]] static Scalar rate_gain_infimum(const MassProperties<Scalar>&, const Trim<Scalar>&,
                                                const DesignWeights<Scalar>& w) noexcept {
    return w.gamma > w.rho_u ? Scalar(0) : std::numeric_limits<Scalar>::quiet_NaN();
  }

  /// The analytic bounds: Eq. (53), Eq. (43a) (= Eq. 49, first part), Eq. (49) corrected at `at.c_omega_eps`.
  [[nodiscard]] static ControlGains<Scalar> gain_bounds(const MassProperties<Scalar>& body, const Trim<Scalar>&,
                                                        const DesignWeights<Scalar>& w,
                                                        const ControlGains<Scalar>& at) noexcept {
    return {HoverVelocityLoop<Scalar>::c_sigma_bound(body, w),
            HoverAttitudeLoop<Scalar>::c_omega_bound(body, w, at.c_omega_eps),
            HoverAttitudeLoop<Scalar>::c_omega_eps_bound(w)};
  }

 private:
  HoverMode(const HoverVelocityLoop<Scalar>& velocity, const HoverAttitudeLoop<Scalar>& attitude) noexcept
      : velocity_(velocity), attitude_(attitude) {}

  HoverVelocityLoop<Scalar> velocity_;
  HoverAttitudeLoop<Scalar> attitude_;
};

using HoverAttitudeLoopd = HoverAttitudeLoop<double>;
using HoverAttitudeLoopf = HoverAttitudeLoop<float>;
using HoverVelocityLoopd = HoverVelocityLoop<double>;
using HoverVelocityLoopf = HoverVelocityLoop<float>;
using HoverModed = HoverMode<double>;
using HoverModef = HoverMode<float>;

}  // namespace nlhinf
