#pragma once
/// @file
/// Mode 2, nonlinear H∞ velocity and attitude control (Sec. V): track Σ0 with Ω0 = 0 and bring
/// the body axes onto the inertial (desired) axes.
///
/// State x = [σ; ε; η; ω] ∈ R¹⁰ in the order of Eq. (35), with q = [η; ε] a unit quaternion;
/// control u = [u_σ; u_ω]; disturbance d = [d_σ; d_ω]. The certificate of Eq. (42) acts on
/// [σ; ε; ω] ∈ R⁹.

#include <cmath>
#include <limits>

#include "nlhinf/core/attitude.hpp"
#include "nlhinf/core/certificate.hpp"
#include "nlhinf/core/cross_product.hpp"
#include "nlhinf/core/gains.hpp"
#include "nlhinf/core/hjpdi.hpp"
#include "nlhinf/core/mass_properties.hpp"
#include "nlhinf/core/rigid_body.hpp"
#include "nlhinf/core/weights.hpp"

namespace nlhinf {

/// Layout of the 10-element attitude-mode state of Eq. (35).
struct AttitudeStateLayout {
  static constexpr int sigma = 0;    ///< σ: elements 0-2
  static constexpr int epsilon = 3;  ///< ε: elements 3-5
  static constexpr int eta = 6;      ///< η: element 6
  static constexpr int omega = 7;    ///< ω: elements 7-9
};

/// x = [σ; ε; η; ω] from σ, the quaternion q = [η; ε] and ω.
template <class Scalar>
[[nodiscard]] Vector<Scalar, 10> make_attitude_state(const Vector3<Scalar>& sigma, const Quaternion<Scalar>& q,
                                                     const Vector3<Scalar>& omega) noexcept {
  // Segment assignments, not a comma initializer: gcc 12 -O3 warns falsely on the latter for float.
  Vector<Scalar, 10> x;
  x.template segment<3>(AttitudeStateLayout::sigma) = sigma;
  x.template segment<3>(AttitudeStateLayout::epsilon) = q.template tail<3>();
  x(AttitudeStateLayout::eta) = q(0);
  x.template segment<3>(AttitudeStateLayout::omega) = omega;
  return x;
}

/// The quaternion q = [η; ε] held in an attitude-mode state.
template <class Scalar>
[[nodiscard]] Quaternion<Scalar> attitude_of(const Vector<Scalar, 10>& x) noexcept {
  return Quaternion<Scalar>(x(AttitudeStateLayout::eta), x(3), x(4), x(5));
}

/// The velocity + attitude controller of Sec. V with its Lyapunov function, HJPDI and certificate.
template <class Scalar>
class VelocityAttitudeMode {
 public:
  using State = Vector<Scalar, 10>;  ///< x = [σ; ε; η; ω]
  using Control = Vector6<Scalar>;
  using Disturbance = Vector6<Scalar>;
  using InputMatrix = Matrix<Scalar, 10, 6>;
  using CertificateMatrix = Matrix<Scalar, 9, 9>;

  VelocityAttitudeMode() noexcept = default;

  /// Validates the weights, Ω0 = 0 (this mode's premise, Sec. III.B) and Cσ, Cω, Cωε > 0.
  [[nodiscard]] static Result<VelocityAttitudeMode> create(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                                           const DesignWeights<Scalar>& weights,
                                                           const ControlGains<Scalar>& gains) noexcept {
    Result<VelocityAttitudeMode> r;
    r.status = validate(weights);
    if (r.status == Status::ok && !trim.finite()) r.status = Status::non_finite_input;
    if (r.status == Status::ok && !trim.body_rate.isZero(Scalar(0))) r.status = Status::trim_body_rate_not_zero;
    if (r.status == Status::ok)
      r.status = detail::validate_positive_gains(gains.c_sigma, gains.c_omega, gains.c_omega_eps);
    if (r.status != Status::ok) return r;
    r.value.body_ = body;
    r.value.trim_ = trim;
    r.value.weights_ = weights;
    r.value.gains_ = gains;
    return r;
  }

  [[nodiscard]] const MassProperties<Scalar>& body() const noexcept { return body_; }
  [[nodiscard]] const Trim<Scalar>& trim() const noexcept { return trim_; }
  [[nodiscard]] const DesignWeights<Scalar>& weights() const noexcept { return weights_; }
  [[nodiscard]] const ControlGains<Scalar>& gains() const noexcept { return gains_; }

  /// Cη of Eq. (41).
  [[nodiscard]] Scalar c_eta() const noexcept { return attitude_gain_eta(gains_, weights_); }

  /// Eq. (39) corrected (ERRATA 1): E = ½ Cσ m_s σᵀσ + ½ Cω ωᵀI_M ω + Cωε ωᵀI_M ε + 2Cη(1 − η).
  /// The paper prints ½ Cσ σᵀσ; only with m_s does Eq. (6) give the law of Eq. (45).
  [[nodiscard]] Scalar lyapunov(const State& x) const noexcept {
    const Vector3<Scalar> s = x.template segment<3>(0), e = x.template segment<3>(3), w = x.template segment<3>(7);
    const Vector3<Scalar> iw = body_.inertia() * w;
    return Scalar(0.5) * gains_.c_sigma * body_.mass() * s.squaredNorm() + Scalar(0.5) * gains_.c_omega * w.dot(iw) +
           gains_.c_omega_eps * iw.dot(e) + Scalar(2) * c_eta() * (Scalar(1) - x(6));
  }

  /// ∂E/∂x = [Cσ m_s σ; Cωε I_M ω; −2Cη; Cω I_M ω + Cωε I_M ε].
  [[nodiscard]] State lyapunov_gradient(const State& x) const noexcept {
    const Matrix3<Scalar>& im = body_.inertia();
    const Vector3<Scalar> e = x.template segment<3>(3), w = x.template segment<3>(7);
    State g;
    g.template segment<3>(0) = gains_.c_sigma * body_.mass() * x.template segment<3>(0);
    g.template segment<3>(3) = gains_.c_omega_eps * (im * w);
    g(6) = -Scalar(2) * c_eta();
    g.template segment<3>(7) = im * (gains_.c_omega * w + gains_.c_omega_eps * e);
    return g;
  }

  /// Eq. (45): u_σ = −(1/ρu²) Cσ σ, u_ω = −(1/ρu²)(Cω ω + Cωε ε).
  [[nodiscard]] Control control(const State& x) const noexcept {
    const Scalar k = Scalar(1) / (weights_.rho_u * weights_.rho_u);
    Control u;
    u.template head<3>() = -k * gains_.c_sigma * x.template segment<3>(0);
    u.template tail<3>() =
        -k * (gains_.c_omega * x.template segment<3>(7) + gains_.c_omega_eps * x.template segment<3>(3));
    return u;
  }

  /// h1ᵀh1 of Eq. (37): ½ m_s ρσ σᵀσ + ½ ρω ωᵀI_M ω + ρη D², D = 2 arccos|η| (Eq. 36).
  [[nodiscard]] Scalar performance_squared(const State& x) const noexcept {
    const Vector3<Scalar> s = x.template segment<3>(0), w = x.template segment<3>(7);
    const Scalar d = geodesic_distance(attitude_of(x));
    return Scalar(0.5) * body_.mass() * weights_.rho_sigma * s.squaredNorm() +
           Scalar(0.5) * weights_.rho_omega * w.dot(body_.inertia() * w) + weights_.rho_eta * d * d;
  }
  /// h1 = ‖h1-vector‖ of Eq. (37).
  [[nodiscard]] Scalar performance(const State& x) const noexcept {
    using std::sqrt;
    return sqrt(performance_squared(x));
  }

  /// f(x) of Eq. (35): [−S(ω)σ + S(Σ0)ω; ½ηω + ½S(ε)ω; −½εᵀω; −I_M⁻¹S(ω)I_M ω].
  [[nodiscard]] State drift(const State& x) const noexcept {
    const Vector3<Scalar> s = x.template segment<3>(0), w = x.template segment<3>(7);
    State f;
    f.template segment<3>(0) = -cross(w, s) + cross(trim_.velocity, w);
    const Quaternion<Scalar> dq = quaternion_rate(attitude_of(x), w);  // Eq. (34)
    f.template segment<3>(3) = dq.template tail<3>();
    f(6) = dq(0);
    f.template segment<3>(7) = -body_.inertia_inverse() * cross(w, body_.inertia() * w);
    return f;
  }

  /// g1 = g2 of Eq. (35): [[m_s⁻¹ I3, 0]; [0, 0]; [0, 0]; [0, I_M⁻¹]].
  [[nodiscard]] InputMatrix input_matrix() const noexcept {
    InputMatrix g = InputMatrix::Zero();
    g.template block<3, 3>(0, 0) = Matrix3<Scalar>::Identity() / body_.mass();
    g.template block<3, 3>(7, 3) = body_.inertia_inverse();
    return g;
  }

  /// Eq. (35): dx/dt = f(x) + g1 d + g2 u.
  [[nodiscard]] State dynamics(const State& x, const Control& u, const Disturbance& d) const noexcept {
    State dx = drift(x);
    dx.template segment<3>(0) += (u.template head<3>() + d.template head<3>()) / body_.mass();
    dx.template segment<3>(7) += body_.inertia_inverse() * (u.template tail<3>() + d.template tail<3>());
    return dx;
  }

  /// Left-hand side of the HJPDI, Eq. (38) (= Eq. 5 with Eqs. 35, 37, 39), at state x.
  /// Bounded above by [σ; ε; ω]ᵀ A [σ; ε; ω] with A of Eq. (42).
  [[nodiscard]] Scalar hjpdi(const State& x) const noexcept {
    const InputMatrix g = input_matrix();
    return hjpdi_left_hand_side<Scalar, 10, 6>(lyapunov_gradient(x), drift(x), g, g, performance_squared(x), weights_);
  }

  /// The central matrix A of Eq. (42), on [σ; ε; ω]:
  ///   A11 = [½Cσ²(γ⁻² − ρu⁻²) + ¼ m_s ρσ] I3,  A13 = ½ Cσ m_s S(Σ0),
  ///   A22 = [½Cωε²(γ⁻² − ρu⁻²) + ½ ρη π²] I3,  A33 = [½Cω²(γ⁻² − ρu⁻²) + (3/2 Cωε + ¼ρω)‖I_M‖] I3.
  [[nodiscard]] CertificateMatrix certificate_matrix() const noexcept {
    const Scalar kappa = weights_.hjpdi_coefficient();
    const Scalar pi = Scalar(3.14159265358979323846);
    const Matrix3<Scalar> id = Matrix3<Scalar>::Identity();
    CertificateMatrix a = CertificateMatrix::Zero();
    a.template block<3, 3>(0, 0) =
        (Scalar(0.5) * gains_.c_sigma * gains_.c_sigma * kappa + Scalar(0.25) * body_.mass() * weights_.rho_sigma) * id;
    a.template block<3, 3>(0, 6) = Scalar(0.5) * gains_.c_sigma * body_.mass() * cross_product_matrix(trim_.velocity);
    a.template block<3, 3>(6, 0) = a.template block<3, 3>(0, 6).transpose();
    a.template block<3, 3>(3, 3) =
        (Scalar(0.5) * gains_.c_omega_eps * gains_.c_omega_eps * kappa + Scalar(0.5) * weights_.rho_eta * pi * pi) * id;
    a.template block<3, 3>(6, 6) =
        (Scalar(0.5) * gains_.c_omega * gains_.c_omega * kappa +
         (Scalar(1.5) * gains_.c_omega_eps + Scalar(0.25) * weights_.rho_omega) * body_.inertia_norm()) *
        id;
    return a;
  }

  /// A of Eq. (42) with λmax(A): negative ⇒ the HJPDI (38) holds at every state with (σ, ε, ω) ≠ 0.
  /// ε decouples from (σ, ω) in Eq. (42), so λmax(A) = max(A22, λmax of the [σ; ω] block): taken
  /// apart, the tiny A22 is not drowned by the rounding of A33 (≈ Cω², 10¹² in physical units).
  [[nodiscard]] Certificate<Scalar, 9> certificate() const noexcept {
    const CertificateMatrix a = certificate_matrix();
    Matrix6<Scalar> velocity_rate;
    velocity_rate.template topLeftCorner<3, 3>() = a.template block<3, 3>(0, 0);
    velocity_rate.template topRightCorner<3, 3>() = a.template block<3, 3>(0, 6);
    velocity_rate.template bottomLeftCorner<3, 3>() = a.template block<3, 3>(6, 0);
    velocity_rate.template bottomRightCorner<3, 3>() = a.template block<3, 3>(6, 6);
    const Scalar lambda = detail::largest_eigenvalue(velocity_rate);
    const Scalar a22 = a(3, 3);
    return Certificate<Scalar, 9>{a, (lambda > a22 || lambda != lambda) ? lambda : a22};
  }

  /// Eq. (10) on A with the [σ; ε] block leading (A22 and A11 decouple, so this is Eqs. 43a-c).
  [[nodiscard]] SchurComplementTest<Scalar> schur_test() const noexcept {
    return schur_complement_test<6>(certificate_matrix());
  }

  /// Eq. (44) margin: Cη Cω − ½ Cωε² ‖I_M‖. With Cη, Cω > 0, positive ⇔ Cη Cω I3 ≻ ½ Cωε² I_M,
  /// which makes E > 0 for every state other than the trim (E ≥ ½[ε; ω]ᵀ[[2Cη I3, Cωε I_M],
  /// [Cωε I_M, Cω I_M]][ε; ω] + ½ Cσ m_s σᵀσ, Sec. V).
  [[nodiscard]] Scalar lyapunov_positivity_margin() const noexcept {
    return c_eta() * gains_.c_omega - Scalar(0.5) * gains_.c_omega_eps * gains_.c_omega_eps * body_.inertia_norm();
  }

  /// Eq. (43a): Cωε > sqrt(ρη π² ρu² γ² / (γ² − ρu²)). +∞ when γ ≤ ρu.
  [[nodiscard]] static Scalar c_omega_eps_bound(const DesignWeights<Scalar>& w) noexcept {
    using std::sqrt;
    if (!(w.gamma > w.rho_u)) return std::numeric_limits<Scalar>::infinity();
    const Scalar pi = Scalar(3.14159265358979323846);
    return sqrt(w.rho_eta * pi * pi * w.bound_factor());
  }

  /// Eq. (43b) (ERRATA 2: ρ_s is ρu): Cσ > sqrt(m_s ρσ ρu² γ² / (2(γ² − ρu²))). +∞ when γ ≤ ρu.
  [[nodiscard]] static Scalar c_sigma_bound(const MassProperties<Scalar>& body,
                                            const DesignWeights<Scalar>& w) noexcept {
    using std::sqrt;
    if (!(w.gamma > w.rho_u)) return std::numeric_limits<Scalar>::infinity();
    return sqrt(body.mass() * w.rho_sigma * w.bound_factor() / Scalar(2));
  }

  /// Eq. (43c) corrected (ERRATA 3, the whole bracket under the root):
  ///   Cω > sqrt( γ²ρu²/(γ² − ρu²) · [(3Cωε + ρω/2)‖I_M‖ − 2 m_s² Σ0ᵀΣ0 Cσ² / (2(γ⁻² − ρu⁻²)Cσ² + m_s ρσ)] ).
  /// This is exactly the Schur condition of A in Eq. (42); +∞ when Cσ fails Eq. (43b).
  [[nodiscard]] static Scalar c_omega_bound(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                            const DesignWeights<Scalar>& w, Scalar c_sigma,
                                            Scalar c_omega_eps) noexcept {
    using std::sqrt;
    const Scalar kappa = w.hjpdi_coefficient();
    const Scalar m = body.mass();
    const Scalar denominator = Scalar(2) * kappa * c_sigma * c_sigma + m * w.rho_sigma;
    if (!(w.gamma > w.rho_u) || !(denominator < Scalar(0))) return std::numeric_limits<Scalar>::infinity();
    const Scalar bracket = (Scalar(3) * c_omega_eps + w.rho_omega / Scalar(2)) * body.inertia_norm() -
                           Scalar(2) * m * m * trim.velocity.squaredNorm() * c_sigma * c_sigma / denominator;
    return sqrt(w.bound_factor() * bracket);
  }

 private:
  MassProperties<Scalar> body_;
  Trim<Scalar> trim_;
  DesignWeights<Scalar> weights_;
  ControlGains<Scalar> gains_;
};

using VelocityAttitudeModed = VelocityAttitudeMode<double>;
using VelocityAttitudeModef = VelocityAttitudeMode<float>;

}  // namespace nlhinf
