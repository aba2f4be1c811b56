#pragma once
/// @file
/// The 10-element state of Eq. (35), x = [σ; ε; η; ω], shared by the modes that carry the attitude
/// in their state (velocity + attitude, hover, the hover velocity loop alone).

#include "nlhinf/control/mode.hpp"

namespace nlhinf {

/// Layout of the state of Eq. (35).
struct AttitudeStateLayout {
  static constexpr int sigma = 0;    ///< σ: elements 0-2
  static constexpr int epsilon = 3;  ///< ε: elements 3-5
  static constexpr int eta = 6;      ///< η: element 6
  static constexpr int omega = 7;    ///< ω: elements 7-9
  static constexpr int size = 10;
};

/// x = [σ; ε; η; ω] of a deviation (σ, ω, q = [η; ε]).
template <class Scalar>
[[nodiscard]] Vector<Scalar, 10> attitude_state(const Deviation<Scalar>& d) noexcept {
  // Segment assignments, not a comma initializer: gcc 12 -O3 warns falsely on the latter for float.
  Vector<Scalar, 10> x;
  x.template segment<3>(AttitudeStateLayout::sigma) = d.sigma;
  x.template segment<3>(AttitudeStateLayout::epsilon) = d.attitude.template tail<3>();
  x(AttitudeStateLayout::eta) = d.attitude(0);
  x.template segment<3>(AttitudeStateLayout::omega) = d.omega;
  return x;
}

/// The deviation held in x = [σ; ε; η; ω].
template <class Scalar>
[[nodiscard]] Deviation<Scalar> attitude_state_deviation(const Vector<Scalar, 10>& x) noexcept {
  return Deviation<Scalar>{x.template segment<3>(AttitudeStateLayout::sigma),
                           x.template segment<3>(AttitudeStateLayout::omega),
                           Quaternion<Scalar>(x(AttitudeStateLayout::eta), x(3), x(4), x(5))};
}

/// The quaternion q = [η; ε] held in x = [σ; ε; η; ω].
template <class Scalar>
[[nodiscard]] Quaternion<Scalar> attitude_of(const Vector<Scalar, 10>& x) noexcept {
  return Quaternion<Scalar>(x(AttitudeStateLayout::eta), x(3), x(4), x(5));
}

/// [σ; ε; ω] of x: the vector the certificate of Eq. (42) acts on.
template <class Scalar>
[[nodiscard]] Vector<Scalar, 9> attitude_certificate_coordinates(const Vector<Scalar, 10>& x) noexcept {
  Vector<Scalar, 9> c;
  c.template head<6>() = x.template head<6>();
  c.template tail<3>() = x.template tail<3>();
  return c;
}

/// ẋ of x = [σ; ε; η; ω] under the force and moment [u_σ + d_σ; u_ω + d_ω] (`force_moment`):
/// Eq. (14) for σ and ω, Eq. (34) for q with the total rate Ω = Ω0 + ω. With u = d = 0 it is f(x)
/// of Eq. (35) (Ω0 = 0) and of Eq. (46a).
template <class Scalar>
[[nodiscard]] Vector<Scalar, 10> attitude_state_dynamics(const MassProperties<Scalar>& body, const Trim<Scalar>& trim,
                                                         const Vector<Scalar, 10>& x,
                                                         const Vector6<Scalar>& force_moment) noexcept {
  const Vector3<Scalar> sigma = x.template segment<3>(AttitudeStateLayout::sigma);
  const Vector3<Scalar> omega = x.template segment<3>(AttitudeStateLayout::omega);
  const RigidBodyRates<Scalar> r =
      perturbation_dynamics(body, trim, sigma, omega, Vector3<Scalar>(force_moment.template head<3>()),
                            Vector3<Scalar>(force_moment.template tail<3>()));
  const Quaternion<Scalar> dq = quaternion_rate(attitude_of(x), Vector3<Scalar>(trim.body_rate + omega));  // Eq. (34)
  Vector<Scalar, 10> dx;
  dx.template segment<3>(AttitudeStateLayout::sigma) = r.velocity;
  dx.template segment<3>(AttitudeStateLayout::epsilon) = dq.template tail<3>();
  dx(AttitudeStateLayout::eta) = dq(0);
  dx.template segment<3>(AttitudeStateLayout::omega) = r.body_rate;
  return dx;
}

}  // namespace nlhinf
