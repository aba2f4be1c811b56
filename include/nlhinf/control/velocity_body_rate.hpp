#pragma once
/// @file
/// Mode 1, nonlinear H∞ velocity and body-rate control (Sec. IV): track Σ0 and Ω0.
///
/// State x = [σ; ω] (deviations from trim), control u = [u_σ; u_ω], disturbance d = [d_σ; d_ω].

#include <cmath>
#include <limits>

#include "nlhinf/core/certificate.hpp"
#include "nlhinf/core/cross_product.hpp"
#include "nlhinf/core/gains.hpp"
#include "nlhinf/core/hjpdi.hpp"
#include "nlhinf/core/mass_properties.hpp"
#include "nlhinf/core/rigid_body.hpp"
#include "nlhinf/core/weights.hpp"

namespace nlhinf {

/// The velocity + body-rate controller of Sec. IV with its Lyapunov function, HJPDI and
/// certificate, for one vehicle, trim, set of weights and gains (Cσ, Cω; Cωε is not used).
template <class Scalar>
class VelocityBodyRateMode {
 public:
  using State = Vector6<Scalar>;        ///< x = [σ; ω]
  using Control = Vector6<Scalar>;      ///< u = [u_σ; u_ω]
  using Disturbance = Vector6<Scalar>;  ///< d = [d_σ; d_ω]
  using InputMatrix = Matrix6<Scalar>;  ///< g1 = g2
  using CertificateMatrix = Matrix6<Scalar>;

  VelocityBodyRateMode() noexcept = default;

  /// Validates the weights (γ > ρu > 0), a finite trim and Cσ, Cω > 0 (E > 0, Eq. 25).
  [[nodiscard]] static Result<VelocityBodyRateMode> create(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                                           const DesignWeights<Scalar>& weights,
                                                           const ControlGains<Scalar>& gains) noexcept {
    Result<VelocityBodyRateMode> r;
    r.status = validate(weights);
    if (r.status == Status::ok && !trim.finite()) r.status = Status::non_finite_input;
    if (r.status == Status::ok) r.status = detail::validate_positive_gains(gains.c_sigma, gains.c_omega, Scalar(1));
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

  /// Eq. (25): E = ½ Cσ m_s σᵀσ + ½ Cω ωᵀ I_M ω.
  [[nodiscard]] Scalar lyapunov(const State& x) const noexcept {
    const Vector3<Scalar> s = x.template head<3>(), w = x.template tail<3>();
    return Scalar(0.5) * gains_.c_sigma * body_.mass() * s.squaredNorm() +
           Scalar(0.5) * gains_.c_omega * w.dot(body_.inertia() * w);
  }

  /// ∂E/∂x = [Cσ m_s σ; Cω I_M ω].
  [[nodiscard]] State lyapunov_gradient(const State& x) const noexcept {
    State g;
    g.template head<3>() = gains_.c_sigma * body_.mass() * x.template head<3>();
    g.template tail<3>() = gains_.c_omega * (body_.inertia() * x.template tail<3>());
    return g;
  }

  /// Eq. (31): u_σ = −(1/ρu²) Cσ σ (31a), u_ω = −(1/ρu²) Cω ω (31b).
  [[nodiscard]] Control control(const State& x) const noexcept {
    const Scalar k = Scalar(1) / (weights_.rho_u * weights_.rho_u);
    Control u;
    u.template head<3>() = -k * gains_.c_sigma * x.template head<3>();
    u.template tail<3>() = -k * gains_.c_omega * x.template tail<3>();
    return u;
  }

  /// h1ᵀh1 of Eq. (21): (ρσ/2) m_s σᵀσ + (ρω/2) ωᵀ I_M ω.
  [[nodiscard]] Scalar performance_squared(const State& x) const noexcept {
    const Vector3<Scalar> s = x.template head<3>(), w = x.template tail<3>();
    return Scalar(0.5) * weights_.rho_sigma * body_.mass() * s.squaredNorm() +
           Scalar(0.5) * weights_.rho_omega * w.dot(body_.inertia() * w);
  }
  /// h1 of Eq. (21), the tracking-performance measure.
  [[nodiscard]] Scalar performance(const State& x) const noexcept {
    using std::sqrt;
    return sqrt(performance_squared(x));
  }

  /// f(x) of Eq. (19a): [−S(Ω0 + ω)σ + S(Σ0)ω; I_M⁻¹S(I_M Ω0)ω − I_M⁻¹S(Ω0 + ω)I_M ω].
  [[nodiscard]] State drift(const State& x) const noexcept {
    const Vector3<Scalar> s = x.template head<3>(), w = x.template tail<3>();
    const Vector3<Scalar> total_rate = trim_.body_rate + w;
    const Matrix3<Scalar>& im = body_.inertia();
    State f;
    f.template head<3>() = -cross(total_rate, s) + cross(trim_.velocity, w);
    f.template tail<3>() = body_.inertia_inverse() * (cross(im * trim_.body_rate, w) - cross(total_rate, im * w));
    return f;
  }

  /// g1 = g2 of Eq. (19b): diag(m_s⁻¹ I3, I_M⁻¹).
  [[nodiscard]] InputMatrix input_matrix() const noexcept {
    InputMatrix g = InputMatrix::Zero();
    g.template topLeftCorner<3, 3>() = Matrix3<Scalar>::Identity() / body_.mass();
    g.template bottomRightCorner<3, 3>() = body_.inertia_inverse();
    return g;
  }

  /// Eq. (16): dx/dt = f(x) + g1 d + g2 u (the exact nonlinear Eq. 14 about trim).
  [[nodiscard]] State dynamics(const State& x, const Control& u, const Disturbance& d) const noexcept {
    State dx = drift(x);
    dx.template head<3>() += (u.template head<3>() + d.template head<3>()) / body_.mass();
    dx.template tail<3>() += body_.inertia_inverse() * (u.template tail<3>() + d.template tail<3>());
    return dx;
  }

  /// Left-hand side of the HJPDI, Eq. (23) (= Eq. 5 with Eqs. 19, 21, 25), at state x.
  /// For this mode it equals xᵀ M x exactly, with M of Eq. (28).
  [[nodiscard]] Scalar hjpdi(const State& x) const noexcept {
    const InputMatrix g = input_matrix();
    return hjpdi_left_hand_side<Scalar, 6, 6>(lyapunov_gradient(x), drift(x), g, g, performance_squared(x), weights_);
  }

  /// The certificate matrix M of Eq. (28):
  ///   M11 = [½(γ⁻² − ρu⁻²)Cσ² + ¼ m_s ρσ] I3,   M12 = ½ Cσ m_s S(Σ0),
  ///   M22 = −½ Cω [S(Ω0) I_M + I_M Sᵀ(Ω0)] + ½(γ⁻² − ρu⁻²)Cω² I3 + ¼ ρω I_M.
  [[nodiscard]] CertificateMatrix certificate_matrix() const noexcept {
    const Scalar kappa = weights_.hjpdi_coefficient();
    const Scalar m = body_.mass();
    const Matrix3<Scalar>& im = body_.inertia();
    const Matrix3<Scalar> s_rate = cross_product_matrix(trim_.body_rate);
    const Matrix3<Scalar> id = Matrix3<Scalar>::Identity();
    CertificateMatrix mat;
    mat.template topLeftCorner<3, 3>() =
        (Scalar(0.5) * kappa * gains_.c_sigma * gains_.c_sigma + Scalar(0.25) * m * weights_.rho_sigma) * id;
    mat.template topRightCorner<3, 3>() = Scalar(0.5) * gains_.c_sigma * m * cross_product_matrix(trim_.velocity);
    mat.template bottomLeftCorner<3, 3>() = mat.template topRightCorner<3, 3>().transpose();
    mat.template bottomRightCorner<3, 3>() = -Scalar(0.5) * gains_.c_omega * (s_rate * im + im * s_rate.transpose()) +
                                             Scalar(0.5) * kappa * gains_.c_omega * gains_.c_omega * id +
                                             Scalar(0.25) * weights_.rho_omega * im;
    return mat;
  }

  /// M of Eq. (28) with λmax(M): negative ⇒ the HJPDI (23) holds at every x ≠ 0.
  [[nodiscard]] Certificate<Scalar, 6> certificate() const noexcept { return make_certificate(certificate_matrix()); }

  /// Eq. (29) via Eq. (10): M11 ≺ 0 (29a) and the Schur complement ≺ 0 (29b).
  [[nodiscard]] SchurComplementTest<Scalar> schur_test() const noexcept {
    return schur_complement_test<3>(certificate_matrix());
  }

  /// Eq. (30a): Cσ > sqrt(m_s ρσ ρu² γ² / (2(γ² − ρu²))). +∞ when γ ≤ ρu.
  [[nodiscard]] static Scalar c_sigma_bound(const MassProperties<Scalar>& body,
                                            const DesignWeights<Scalar>& w) noexcept {
    using std::sqrt;
    if (!(w.gamma > w.rho_u)) return std::numeric_limits<Scalar>::infinity();
    return sqrt(body.mass() * w.rho_sigma * w.bound_factor() / Scalar(2));
  }

  /// Eq. (30b): Cω > γ²ρu²/(γ² − ρu²) [‖Ω0‖‖I_M‖ + sqrt(Ω0ᵀΩ0 ‖I_M‖² + α(Cσ))], with
  ///   α(Cσ) = ½(ρu⁻² − γ⁻²)[ρω‖I_M‖ − 4Cσ² m_s² Σ0ᵀΣ0 / (2(γ⁻² − ρu⁻²)Cσ² + m_s ρσ)].
  /// A sufficient condition (norms of each term of Eq. 29b). +∞ when Cσ does not satisfy Eq. (30a):
  /// then M11 is not negative definite and no Cω makes M ≺ 0.
  [[nodiscard]] static Scalar c_omega_bound(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                            const DesignWeights<Scalar>& w, Scalar c_sigma) noexcept {
    using std::sqrt;
    const Scalar kappa = w.hjpdi_coefficient();
    const Scalar m = body.mass();
    const Scalar denominator = Scalar(2) * kappa * c_sigma * c_sigma + m * w.rho_sigma;  // = 4 M11 (scalar)
    if (!(w.gamma > w.rho_u) || !(denominator < Scalar(0))) return std::numeric_limits<Scalar>::infinity();
    const Scalar norm_i = body.inertia_norm();
    const Scalar rate = trim.body_rate.norm();
    const Scalar alpha =
        Scalar(-0.5) * kappa *
        (w.rho_omega * norm_i - Scalar(4) * c_sigma * c_sigma * m * m * trim.velocity.squaredNorm() / denominator);
    return w.bound_factor() * (rate * norm_i + sqrt(rate * rate * norm_i * norm_i + alpha));
  }

 private:
  MassProperties<Scalar> body_;
  Trim<Scalar> trim_;
  DesignWeights<Scalar> weights_;
  ControlGains<Scalar> gains_;
};

using VelocityBodyRateModed = VelocityBodyRateMode<double>;
using VelocityBodyRateModef = VelocityBodyRateMode<float>;

}  // namespace nlhinf
