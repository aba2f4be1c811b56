#pragma once
/// @file
/// Mode 3, nonlinear H∞ hovering control (Sec. VI): Σ0 = Ω0 = 0. The attitude loop (Eqs. 46-49)
/// and the velocity loop (Eqs. 50-53) are designed and usable separately (the paper's Fig. 7 runs
/// the velocity loop alone); HoverMode closes both on the full 6-DOF state.

#include <cmath>
#include <limits>

#include "nlhinf/control/velocity_attitude.hpp"
#include "nlhinf/core/attitude.hpp"
#include "nlhinf/core/certificate.hpp"
#include "nlhinf/core/gains.hpp"
#include "nlhinf/core/hjpdi.hpp"
#include "nlhinf/core/mass_properties.hpp"
#include "nlhinf/core/weights.hpp"

namespace nlhinf {

/// Hovering attitude loop, Sec. VI.A: state x = [ε; η; ω] ∈ R⁷ (Eq. 46a), control and
/// disturbance the moments u_ω, d_ω. Uses Cω and Cωε (Cσ is ignored).
template <class Scalar>
class HoverAttitudeLoop {
 public:
  using State = Vector<Scalar, 7>;  ///< [ε; η; ω]
  using Control = Vector3<Scalar>;
  using Disturbance = Vector3<Scalar>;
  using InputMatrix = Matrix<Scalar, 7, 3>;
  using CertificateMatrix = Matrix6<Scalar>;  ///< on [ε; ω]

  HoverAttitudeLoop() noexcept = default;

  /// Validates the weights and Cω, Cωε > 0.
  [[nodiscard]] static Result<HoverAttitudeLoop> create(const MassProperties<Scalar>& body,
                                                        const DesignWeights<Scalar>& weights,
                                                        const ControlGains<Scalar>& gains) noexcept {
    Result<HoverAttitudeLoop> r;
    r.status = validate(weights);
    if (r.status == Status::ok) r.status = detail::validate_positive_gains(gains.c_omega, gains.c_omega_eps, Scalar(1));
    if (r.status != Status::ok) return r;
    r.value.body_ = body;
    r.value.weights_ = weights;
    r.value.gains_ = gains;
    return r;
  }

  /// x = [ε; η; ω] from the quaternion q = [η; ε] and ω.
  [[nodiscard]] static State make_state(const Quaternion<Scalar>& q, const Vector3<Scalar>& omega) noexcept {
    State x;  // segment assignments: see make_attitude_state
    x.template head<3>() = q.template tail<3>();
    x(3) = q(0);
    x.template tail<3>() = omega;
    return x;
  }

  [[nodiscard]] const MassProperties<Scalar>& body() const noexcept { return body_; }
  [[nodiscard]] const DesignWeights<Scalar>& weights() const noexcept { return weights_; }
  [[nodiscard]] const ControlGains<Scalar>& gains() const noexcept { return gains_; }
  /// Cη of Eq. (41).
  [[nodiscard]] Scalar c_eta() const noexcept { return attitude_gain_eta(gains_, weights_); }

  /// Eq. (47): E = ½ Cω ωᵀI_M ω + Cωε ωᵀI_M ε + 2Cη(1 − η).
  [[nodiscard]] Scalar lyapunov(const State& x) const noexcept {
    const Vector3<Scalar> e = x.template head<3>(), w = x.template tail<3>();
    const Vector3<Scalar> iw = body_.inertia() * w;
    return Scalar(0.5) * gains_.c_omega * w.dot(iw) + gains_.c_omega_eps * iw.dot(e) +
           Scalar(2) * c_eta() * (Scalar(1) - x(3));
  }

  /// ∂E/∂x = [Cωε I_M ω; −2Cη; Cω I_M ω + Cωε I_M ε].
  [[nodiscard]] State lyapunov_gradient(const State& x) const noexcept {
    const Vector3<Scalar> e = x.template head<3>(), w = x.template tail<3>();
    State g;
    g.template head<3>() = gains_.c_omega_eps * (body_.inertia() * w);
    g(3) = -Scalar(2) * c_eta();
    g.template tail<3>() = body_.inertia() * (gains_.c_omega * w + gains_.c_omega_eps * e);
    return g;
  }

  /// Eq. (48): u_ω = −(1/ρu²)(Cω ω + Cωε ε).
  [[nodiscard]] Control control(const State& x) const noexcept {
    return -(gains_.c_omega * x.template tail<3>() + gains_.c_omega_eps * x.template head<3>()) /
           (weights_.rho_u * weights_.rho_u);
  }

  /// h1ᵀh1 of Eq. (46b): ½ ρω ωᵀI_M ω + ρη D², D = 2 arccos|η|.
  [[nodiscard]] Scalar performance_squared(const State& x) const noexcept {
    const Vector3<Scalar> w = x.template tail<3>();
    const Scalar d = geodesic_distance(Quaternion<Scalar>(x(3), x(0), x(1), x(2)));
    return Scalar(0.5) * weights_.rho_omega * w.dot(body_.inertia() * w) + weights_.rho_eta * d * d;
  }
  [[nodiscard]] Scalar performance(const State& x) const noexcept {
    using std::sqrt;
    return sqrt(performance_squared(x));
  }

  /// f(x) of Eq. (46a): [½ηω + ½S(ε)ω; −½εᵀω; −I_M⁻¹S(ω)I_M ω].
  [[nodiscard]] State drift(const State& x) const noexcept {
    const Vector3<Scalar> w = x.template tail<3>();
    const Quaternion<Scalar> dq = quaternion_rate(Quaternion<Scalar>(x(3), x(0), x(1), x(2)), w);  // Eq. (34)
    State f;
    f.template head<3>() = dq.template tail<3>();
    f(3) = dq(0);
    f.template tail<3>() = -body_.inertia_inverse() * cross(w, body_.inertia() * w);
    return f;
  }

  /// g1 = g2 of Eq. (46a): [0; 0; I_M⁻¹].
  [[nodiscard]] InputMatrix input_matrix() const noexcept {
    InputMatrix g = InputMatrix::Zero();
    g.template bottomRows<3>() = body_.inertia_inverse();
    return g;
  }

  /// Eq. (46a): dx/dt = f(x) + g1 d_ω + g2 u_ω.
  [[nodiscard]] State dynamics(const State& x, const Control& u, const Disturbance& d) const noexcept {
    State dx = drift(x);
    dx.template tail<3>() += body_.inertia_inverse() * (u + d);
    return dx;
  }

  /// Left-hand side of this loop's HJPDI (Eq. 5 with Eqs. 46, 47) at x.
  [[nodiscard]] Scalar hjpdi(const State& x) const noexcept {
    const InputMatrix g = input_matrix();
    return hjpdi_left_hand_side<Scalar, 7, 3>(lyapunov_gradient(x), drift(x), g, g, performance_squared(x), weights_);
  }

  /// diag(A22, A33) of Eq. (42) on [ε; ω]: the attitude part of Eq. (42), which Eq. (49) makes ≺ 0.
  [[nodiscard]] CertificateMatrix certificate_matrix() const noexcept {
    const Scalar kappa = weights_.hjpdi_coefficient();
    const Scalar pi = Scalar(3.14159265358979323846);
    CertificateMatrix a = CertificateMatrix::Zero();
    a.template topLeftCorner<3, 3>().diagonal().setConstant(
        Scalar(0.5) * gains_.c_omega_eps * gains_.c_omega_eps * kappa + Scalar(0.5) * weights_.rho_eta * pi * pi);
    a.template bottomRightCorner<3, 3>().diagonal().setConstant(
        Scalar(0.5) * gains_.c_omega * gains_.c_omega * kappa +
        (Scalar(1.5) * gains_.c_omega_eps + Scalar(0.25) * weights_.rho_omega) * body_.inertia_norm());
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
    return VelocityAttitudeMode<Scalar>::c_omega_eps_bound(w);
  }

  /// Eq. (49) corrected (ERRATA 4, ‖I_M‖ inside the root; Eq. 43c with Σ0 = 0):
  ///   Cω > sqrt( γ²ρu² (3Cωε + ρω/2) ‖I_M‖ / (γ² − ρu²) ).
  [[nodiscard]] static Scalar c_omega_bound(const MassProperties<Scalar>& body, const DesignWeights<Scalar>& w,
                                            Scalar c_omega_eps) noexcept {
    using std::sqrt;
    if (!(w.gamma > w.rho_u)) return std::numeric_limits<Scalar>::infinity();
    return sqrt(w.bound_factor() * (Scalar(3) * c_omega_eps + w.rho_omega / Scalar(2)) * body.inertia_norm());
  }

 private:
  MassProperties<Scalar> body_;
  DesignWeights<Scalar> weights_;
  ControlGains<Scalar> gains_;
};

/// Hovering velocity loop, Sec. VI.B: state σ, control and disturbance the forces u_σ, d_σ. The
/// body rate ω enters the dynamics (Eq. 50a) as an external signal. Uses Cσ only.
template <class Scalar>
class HoverVelocityLoop {
 public:
  using State = Vector3<Scalar>;  ///< σ
  using Control = Vector3<Scalar>;
  using Disturbance = Vector3<Scalar>;
  using InputMatrix = Matrix3<Scalar>;
  using CertificateMatrix = Matrix3<Scalar>;

  HoverVelocityLoop() noexcept = default;

  /// Validates the weights and Cσ > 0.
  [[nodiscard]] static Result<HoverVelocityLoop> create(const MassProperties<Scalar>& body,
                                                        const DesignWeights<Scalar>& weights,
                                                        const ControlGains<Scalar>& gains) noexcept {
    Result<HoverVelocityLoop> r;
    r.status = validate(weights);
    if (r.status == Status::ok) r.status = detail::validate_positive_gains(gains.c_sigma, Scalar(1), Scalar(1));
    if (r.status != Status::ok) return r;
    r.value.body_ = body;
    r.value.weights_ = weights;
    r.value.gains_ = gains;
    return r;
  }

  [[nodiscard]] const MassProperties<Scalar>& body() const noexcept { return body_; }
  [[nodiscard]] const DesignWeights<Scalar>& weights() const noexcept { return weights_; }
  [[nodiscard]] const ControlGains<Scalar>& gains() const noexcept { return gains_; }

  /// Eq. (51): E = ½ Cσ m_s σᵀσ.
  [[nodiscard]] Scalar lyapunov(const State& sigma) const noexcept {
    return Scalar(0.5) * gains_.c_sigma * body_.mass() * sigma.squaredNorm();
  }
  /// ∂E/∂σ = Cσ m_s σ.
  [[nodiscard]] State lyapunov_gradient(const State& sigma) const noexcept {
    return gains_.c_sigma * body_.mass() * sigma;
  }
  /// Eq. (52) (ERRATA 2: ρ_v is ρu): u_σ = −(1/ρu²) Cσ σ.
  [[nodiscard]] Control control(const State& sigma) const noexcept {
    return -gains_.c_sigma * sigma / (weights_.rho_u * weights_.rho_u);
  }
  /// h1ᵀh1 of Eq. (50b): ½ ρσ m_s σᵀσ.
  [[nodiscard]] Scalar performance_squared(const State& sigma) const noexcept {
    return Scalar(0.5) * weights_.rho_sigma * body_.mass() * sigma.squaredNorm();
  }
  /// h1 = (½ ρσ m_s σᵀσ)^½ (Eq. 50b corrected, ERRATA 5: the paper omits the square root).
  [[nodiscard]] Scalar performance(const State& sigma) const noexcept {
    using std::sqrt;
    return sqrt(performance_squared(sigma));
  }
  /// f of Eq. (50a): −S(ω)σ, with ω the current body rate.
  [[nodiscard]] State drift(const State& sigma, const Vector3<Scalar>& omega) const noexcept {
    return -cross(omega, sigma);
  }
  /// g1 = g2 = m_s⁻¹ I3 (Eq. 50a).
  [[nodiscard]] InputMatrix input_matrix() const noexcept { return InputMatrix::Identity() / body_.mass(); }
  /// Eq. (50a): dσ/dt = −S(ω)σ + m_s⁻¹ d_σ + m_s⁻¹ u_σ.
  [[nodiscard]] State dynamics(const State& sigma, const Vector3<Scalar>& omega, const Control& u,
                               const Disturbance& d) const noexcept {
    return drift(sigma, omega) + (u + d) / body_.mass();
  }

  /// Left-hand side of this loop's HJPDI (Eq. 5 with Eqs. 50, 51) at σ, for body rate ω; the
  /// coupling term Cσ m_s σᵀ[−S(ω)σ] vanishes (Sec. VI.B), so the value does not depend on ω.
  [[nodiscard]] Scalar hjpdi(const State& sigma, const Vector3<Scalar>& omega) const noexcept {
    const InputMatrix g = input_matrix();
    return hjpdi_left_hand_side<Scalar, 3, 3>(lyapunov_gradient(sigma), drift(sigma, omega), g, g,
                                              performance_squared(sigma), weights_);
  }

  /// The loop's certificate: [½(γ⁻² − ρu⁻²)Cσ² + ¼ m_s ρσ] I3 (A11 of Eq. 42); the HJPDI equals σᵀ M σ.
  [[nodiscard]] CertificateMatrix certificate_matrix() const noexcept {
    return (Scalar(0.5) * weights_.hjpdi_coefficient() * gains_.c_sigma * gains_.c_sigma +
            Scalar(0.25) * body_.mass() * weights_.rho_sigma) *
           CertificateMatrix::Identity();
  }
  /// λmax: the matrix is a multiple of I3.
  [[nodiscard]] Certificate<Scalar, 3> certificate() const noexcept {
    const CertificateMatrix a = certificate_matrix();
    return Certificate<Scalar, 3>{a, a(0, 0)};
  }

  /// Eq. (53): Cσ > sqrt(m_s ρσ ρu² γ² / (2(γ² − ρu²))).
  [[nodiscard]] static Scalar c_sigma_bound(const MassProperties<Scalar>& body,
                                            const DesignWeights<Scalar>& w) noexcept {
    return VelocityAttitudeMode<Scalar>::c_sigma_bound(body, w);
  }

 private:
  MassProperties<Scalar> body_;
  DesignWeights<Scalar> weights_;
  ControlGains<Scalar> gains_;
};

/// Both hover loops closed on the full 6-DOF state x = [σ; ε; η; ω] (layout of Eq. 35, Σ0 = Ω0 = 0).
/// The paper notes (end of Sec. VI) that this equals the velocity + attitude law with Σ0 = 0.
template <class Scalar>
class HoverMode {
 public:
  using State = Vector<Scalar, 10>;
  using Control = Vector6<Scalar>;
  using Disturbance = Vector6<Scalar>;
  using InputMatrix = Matrix<Scalar, 10, 6>;
  using CertificateMatrix = Matrix<Scalar, 9, 9>;  ///< on [σ; ε; ω]

  HoverMode() noexcept = default;

  [[nodiscard]] static Result<HoverMode> create(const MassProperties<Scalar>& body,
                                                const DesignWeights<Scalar>& weights,
                                                const ControlGains<Scalar>& gains) noexcept {
    Result<HoverMode> r;
    const auto velocity = HoverVelocityLoop<Scalar>::create(body, weights, gains);
    const auto attitude = HoverAttitudeLoop<Scalar>::create(body, weights, gains);
    r.status = velocity.ok() ? attitude.status : velocity.status;
    if (r.status != Status::ok) return r;
    r.value.velocity_ = velocity.value;
    r.value.attitude_ = attitude.value;
    return r;
  }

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
  [[nodiscard]] Control control(const State& x) const noexcept {
    Control u;
    u.template head<3>() = velocity_.control(x.template head<3>());
    u.template tail<3>() = attitude_.control(x.template tail<7>());
    return u;
  }
  /// h1ᵀh1 of Eq. (37) with both loops: Eq. (50b) + Eq. (46b).
  [[nodiscard]] Scalar performance_squared(const State& x) const noexcept {
    return velocity_.performance_squared(x.template head<3>()) + attitude_.performance_squared(x.template tail<7>());
  }
  /// h1 of Eq. (37) with Σ0 = 0.
  [[nodiscard]] Scalar performance(const State& x) const noexcept {
    using std::sqrt;
    return sqrt(performance_squared(x));
  }
  /// f(x) of Eq. (35) with Σ0 = 0: [−S(ω)σ; Eq. (46a) drift].
  [[nodiscard]] State drift(const State& x) const noexcept {
    State f;
    f.template head<3>() = velocity_.drift(x.template head<3>(), x.template tail<3>());
    f.template tail<7>() = attitude_.drift(x.template tail<7>());
    return f;
  }
  /// g1 = g2 of Eq. (35).
  [[nodiscard]] InputMatrix input_matrix() const noexcept {
    InputMatrix g = InputMatrix::Zero();
    g.template block<3, 3>(0, 0) = velocity_.input_matrix();
    g.template block<3, 3>(7, 3) = velocity_.body().inertia_inverse();
    return g;
  }
  /// Eq. (35) with Σ0 = 0: dx/dt = f(x) + g1 d + g2 u.
  [[nodiscard]] State dynamics(const State& x, const Control& u, const Disturbance& d) const noexcept {
    State dx;
    dx.template head<3>() =
        velocity_.dynamics(x.template head<3>(), x.template tail<3>(), u.template head<3>(), d.template head<3>());
    dx.template tail<7>() = attitude_.dynamics(x.template tail<7>(), u.template tail<3>(), d.template tail<3>());
    return dx;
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
  /// Eq. (10) with the [σ; ε] block leading.
  [[nodiscard]] SchurComplementTest<Scalar> schur_test() const noexcept {
    return schur_complement_test<6>(certificate_matrix());
  }

 private:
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
