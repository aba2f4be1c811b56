#pragma once
/// @file
/// The 6-element state x = [σ; ω] of Eq. (16), shared by the modes whose state has no attitude
/// (velocity + body rate, the open loop).

#include "nlhinf/control/mode.hpp"

namespace nlhinf {

/// x = [σ; ω] of a deviation (its attitude is not part of it).
template <class Scalar>
[[nodiscard]] Vector6<Scalar> velocity_rate_state(const Deviation<Scalar>& d) noexcept {
  Vector6<Scalar> x;
  x.template head<3>() = d.sigma;
  x.template tail<3>() = d.omega;
  return x;
}

/// The deviation held in x = [σ; ω] (attitude: identity).
template <class Scalar>
[[nodiscard]] Deviation<Scalar> velocity_rate_deviation(const Vector6<Scalar>& x) noexcept {
  return Deviation<Scalar>{x.template head<3>(), x.template tail<3>(), identity_quaternion<Scalar>()};
}

/// ẋ of x = [σ; ω] under the force and moment [u_σ + d_σ; u_ω + d_ω] (`force_moment`): Eq. (14).
template <class Scalar>
[[nodiscard]] Vector6<Scalar> velocity_rate_dynamics(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                                     const Vector6<Scalar>& x,
                                                     const Vector6<Scalar>& force_moment) noexcept {
  const RigidBodyRates<Scalar> r = perturbation_dynamics(
      body, trim, Vector3<Scalar>(x.template head<3>()), Vector3<Scalar>(x.template tail<3>()),
      Vector3<Scalar>(force_moment.template head<3>()), Vector3<Scalar>(force_moment.template tail<3>()));
  Vector6<Scalar> dx;
  dx.template head<3>() = r.velocity;
  dx.template tail<3>() = r.body_rate;
  return dx;
}

/// g1 = g2 of Eq. (19b): diag(m_s⁻¹ I3, I_M⁻¹).
template <class Scalar>
[[nodiscard]] Matrix6<Scalar> velocity_rate_input_matrix(const MassProperties<Scalar>& body) noexcept {
  Matrix6<Scalar> g = Matrix6<Scalar>::Zero();
  g.template topLeftCorner<3, 3>() = Matrix3<Scalar>::Identity() / body.mass();
  g.template bottomRightCorner<3, 3>() = body.inertia_inverse();
  return g;
}

}  // namespace nlhinf
