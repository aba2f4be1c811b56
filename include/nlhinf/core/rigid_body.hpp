#pragma once
/// @file
/// Six-degree-of-freedom rigid-body dynamics in body axes (Sec. III): total variables (Eq. 12),
/// trim force and moment, the perturbation form about trim (Eq. 14) and its linearization (Eq. 15).

#include "nlhinf/core/cross_product.hpp"
#include "nlhinf/core/mass_properties.hpp"
#include "nlhinf/detail/finite.hpp"

namespace nlhinf {

/// The equilibrium to be tracked: Σ0 = [U0, V0, W0] (velocity) and Ω0 = [P0, Q0, R0] (body rate).
template <class Scalar>
struct Trim {
  Vector3<Scalar> velocity = Vector3<Scalar>::Zero();   ///< Σ0
  Vector3<Scalar> body_rate = Vector3<Scalar>::Zero();  ///< Ω0

  [[nodiscard]] bool finite() const noexcept { return detail::all_finite(velocity) && detail::all_finite(body_rate); }
};

using Trimd = Trim<double>;
using Trimf = Trim<float>;

/// Time derivative of the translational and rotational velocities.
template <class Scalar>
struct RigidBodyRates {
  Vector3<Scalar> velocity;   ///< dΣ/dt or dσ/dt
  Vector3<Scalar> body_rate;  ///< dΩ/dt or dω/dt
};

/// Eq. (12): m_s dΣ/dt = −m_s S(Ω) Σ + u_Σ + d_σ,  I_M dΩ/dt = −S(Ω) I_M Ω + u_Ω + d_ω,
/// in total variables Σ, Ω with total force u_Σ and moment u_Ω (disturbance included by the caller).
template <class Scalar>
[[nodiscard]] RigidBodyRates<Scalar> total_dynamics(const MassProperties<Scalar>& body, const Vector3<Scalar>& velocity,
                                                    const Vector3<Scalar>& body_rate, const Vector3<Scalar>& force,
                                                    const Vector3<Scalar>& moment) noexcept {
  RigidBodyRates<Scalar> d;
  d.velocity = -cross(body_rate, velocity) + force / body.mass();                                  // Eq. (12a)
  d.body_rate = body.inertia_inverse() * (moment - cross(body_rate, body.inertia() * body_rate));  // Eq. (12b)
  return d;
}

/// Trim force u_Σ0 = m_s S(Ω0) Σ0 (below Eq. 13): holds Σ0, Ω0 in equilibrium.
template <class Scalar>
[[nodiscard]] Vector3<Scalar> trim_force(const MassProperties<Scalar>& body, const Trim<Scalar>& trim) noexcept {
  return body.mass() * cross(trim.body_rate, trim.velocity);
}

/// Trim moment u_Ω0 = S(Ω0) I_M Ω0 (below Eq. 13).
template <class Scalar>
[[nodiscard]] Vector3<Scalar> trim_moment(const MassProperties<Scalar>& body, const Trim<Scalar>& trim) noexcept {
  return cross(trim.body_rate, body.inertia() * trim.body_rate);
}

/// Eq. (14): the dynamics of the deviations σ = Σ − Σ0, ω = Ω − Ω0 about one trim, under the
/// force u_σ + d_σ and moment u_ω + d_ω (control plus disturbance, deviations from the trim force
/// and moment):
///   dσ/dt = −S(ω)σ − S(Ω0)σ − S(ω)Σ0 + (u_σ + d_σ)/m_s                               (14a)
///   dω/dt = −I_M⁻¹[S(ω)I_M ω + S(ω)I_M Ω0 + S(Ω0)I_M ω] + I_M⁻¹(u_ω + d_ω)            (14b)
/// evaluated, with the total rate Ω = Ω0 + ω, as
///   dσ/dt = −Ω × σ − ω × Σ0 + (u_σ + d_σ)/m_s,   dω/dt = I_M⁻¹[u_ω + d_ω − Ω × I_M Ω + Ω0 × I_M Ω0]
/// (the same equation regrouped: three cross products instead of five, the fastest form). The
/// moment terms cancel to an absolute ε|Ω0|²‖I_M‖ as ω → 0 (relative accuracy of dω/dt is lost
/// only where dω/dt itself is that small: 1e-12 of it at |ω| = 1e-4 rad/s on the F-16; the trim
/// stays an exact equilibrium). The one home of Eq. (14): every mode's drift and the closed-loop
/// simulation evaluate it here. What does not change with the state (1/m_s, the trim moment
/// Ω0 × I_M Ω0) is computed once, at construction.
template <class Scalar>
class PerturbationDynamics {
 public:
  PerturbationDynamics(const MassProperties<Scalar>& body, const Trim<Scalar>& trim) noexcept
      : body_(body), trim_(trim), inverse_mass_(Scalar(1) / body.mass()), trim_moment_(trim_moment(body, trim)) {}

  [[nodiscard]] const MassProperties<Scalar>& body() const noexcept { return body_; }
  [[nodiscard]] const Trim<Scalar>& trim() const noexcept { return trim_; }

  /// dσ/dt, dω/dt of Eq. (14) at σ, ω under the total force deviation `force` = u_σ + d_σ and moment
  /// deviation `moment` = u_ω + d_ω (lbf and ft·lbf, or N and N·m).
  [[nodiscard]] EIGEN_ALWAYS_INLINE RigidBodyRates<Scalar> operator()(const Vector3<Scalar>& sigma,
                                                                      const Vector3<Scalar>& omega,
                                                                      const Vector3<Scalar>& force,
                                                                      const Vector3<Scalar>& moment) const noexcept {
    const Vector3<Scalar> rate = trim_.body_rate + omega;  // Ω
    RigidBodyRates<Scalar> d;
    d.velocity = force * inverse_mass_ - cross(rate, sigma) - cross(omega, trim_.velocity);  // Eq. (14a)
    const Vector3<Scalar> angular_momentum = body_.inertia().lazyProduct(rate);              // I_M Ω
    const Vector3<Scalar> net = moment - cross(rate, angular_momentum) + trim_moment_;
    d.body_rate = body_.inertia_inverse().lazyProduct(net);  // Eq. (14b)
    return d;
  }

 private:
  MassProperties<Scalar> body_;
  Trim<Scalar> trim_;
  Scalar inverse_mass_;
  Vector3<Scalar> trim_moment_;  ///< Ω0 × I_M Ω0
};

/// Eq. (14) at one state (PerturbationDynamics, for a single evaluation).
template <class Scalar>
[[nodiscard]] RigidBodyRates<Scalar> perturbation_dynamics(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                                           const Vector3<Scalar>& sigma, const Vector3<Scalar>& omega,
                                                           const Vector3<Scalar>& force,
                                                           const Vector3<Scalar>& moment) noexcept {
  return PerturbationDynamics<Scalar>(body, trim)(sigma, omega, force, moment);
}

/// ẋ = A x + B1 d + B2 u with x = [σ; ω], d = [d_σ; d_ω], u = [u_σ; u_ω] (Eq. 15).
template <class Scalar>
struct Linearization {
  Matrix6<Scalar> a;
  Matrix6<Scalar> b1;
  Matrix6<Scalar> b2;
};

/// Eq. (15): A = [[−S(Ω0), S(Σ0)], [0, I_M⁻¹S(I_M Ω0) − I_M⁻¹S(Ω0)I_M]],
/// B1 = B2 = diag(m_s⁻¹ I3, I_M⁻¹): Eq. (14) without its second-degree terms.
template <class Scalar>
[[nodiscard]] Linearization<Scalar> linearize(const MassProperties<Scalar>& body, const Trim<Scalar>& trim) noexcept {
  const Matrix3<Scalar>& im = body.inertia();
  const Matrix3<Scalar>& im_inv = body.inertia_inverse();
  Linearization<Scalar> lin;
  lin.a.setZero();
  lin.a.template topLeftCorner<3, 3>() = -cross_product_matrix(trim.body_rate);
  lin.a.template topRightCorner<3, 3>() = cross_product_matrix(trim.velocity);
  lin.a.template bottomRightCorner<3, 3>() =
      im_inv * cross_product_matrix((im * trim.body_rate).eval()) - im_inv * cross_product_matrix(trim.body_rate) * im;
  lin.b1.setZero();
  lin.b1.template topLeftCorner<3, 3>() = Matrix3<Scalar>::Identity() / body.mass();
  lin.b1.template bottomRightCorner<3, 3>() = im_inv;
  lin.b2 = lin.b1;
  return lin;
}

using Linearizationd = Linearization<double>;
using Linearizationf = Linearization<float>;

}  // namespace nlhinf
