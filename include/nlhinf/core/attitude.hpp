#pragma once
/// @file
/// Attitude: Euler 3-2-1 angles, the attitude quaternion q = [η, ε] (scalar first), the
/// direction-cosine matrix Π from inertial to body axes, quaternion kinematics and the geodesic
/// metric D(Π, I3) (Sec. II Definition 3, Sec. V).
///
/// Conventions (ERRATA 7, docs/conventions.md): Π maps inertial to body components, v_B = Π v_I,
/// and is the standard yaw ψ – pitch θ – roll φ (3-2-1) matrix. In terms of q,
/// Π = (η² − εᵀε) I3 + 2 ε εᵀ − 2 η S(ε). With this Π the kinematics is dΠ/dt = −S(ω) Π; the
/// paper's Eq. (33), dΠ/dt = Π S(ω), holds for Πᵀ. Eq. (34) is consistent with both q and Π.

#include <algorithm>
#include <cmath>

#include "nlhinf/core/constants.hpp"
#include "nlhinf/core/cross_product.hpp"
#include "nlhinf/core/status.hpp"
#include "nlhinf/detail/finite.hpp"

namespace nlhinf {

/// Euler angles of the 3-2-1 sequence, radians: roll φ, pitch θ, yaw ψ.
template <class Scalar>
struct Euler321 {
  Scalar roll{};   ///< φ
  Scalar pitch{};  ///< θ
  Scalar yaw{};    ///< ψ
};

/// The identity attitude q = [1, 0, 0, 0].
template <class Scalar>
[[nodiscard]] Quaternion<Scalar> identity_quaternion() noexcept {
  return Quaternion<Scalar>(Scalar(1), Scalar(0), Scalar(0), Scalar(0));
}

/// Quaternion of a 3-2-1 Euler sequence (the formula printed above Eq. 34); a unit vector.
template <class Scalar>
[[nodiscard]] Quaternion<Scalar> quaternion_from_euler(const Euler321<Scalar>& e) noexcept {
  using std::cos;
  using std::sin;
  const Scalar cf = cos(e.roll / 2), sf = sin(e.roll / 2);
  const Scalar ct = cos(e.pitch / 2), st = sin(e.pitch / 2);
  const Scalar cp = cos(e.yaw / 2), sp = sin(e.yaw / 2);
  return Quaternion<Scalar>(cp * ct * cf + sp * st * sf,   // η
                            cp * ct * sf - sp * st * cf,   // ε1
                            cp * st * cf + sp * ct * sf,   // ε2
                            sp * ct * cf - cp * st * sf);  // ε3
}

/// 3-2-1 Euler angles of a unit quaternion (inverse of quaternion_from_euler; θ in [−π/2, π/2],
/// φ and ψ in (−π, π]). At θ = ±π/2 (gimbal lock) only φ ∓ ψ is defined.
template <class Scalar>
[[nodiscard]] Euler321<Scalar> euler_from_quaternion(const Quaternion<Scalar>& q) noexcept {
  using std::asin;
  using std::atan2;
  const Scalar h = q(0), e1 = q(1), e2 = q(2), e3 = q(3);
  Euler321<Scalar> e;
  e.roll = atan2(Scalar(2) * (h * e1 + e2 * e3), Scalar(1) - Scalar(2) * (e1 * e1 + e2 * e2));
  e.pitch = asin(std::clamp(Scalar(2) * (h * e2 - e3 * e1), Scalar(-1), Scalar(1)));
  e.yaw = atan2(Scalar(2) * (h * e3 + e1 * e2), Scalar(1) - Scalar(2) * (e2 * e2 + e3 * e3));
  return e;
}

/// Direction-cosine matrix of Eq. (32) (ERRATA 7: the standard 3-2-1 matrix), inertial → body.
template <class Scalar>
[[nodiscard]] Matrix3<Scalar> direction_cosine_matrix(const Euler321<Scalar>& e) noexcept {
  using std::cos;
  using std::sin;
  const Scalar cf = cos(e.roll), sf = sin(e.roll);
  const Scalar ct = cos(e.pitch), st = sin(e.pitch);
  const Scalar cp = cos(e.yaw), sp = sin(e.yaw);
  Matrix3<Scalar> m;
  m << ct * cp, ct * sp, -st,                                   //
      sf * st * cp - cf * sp, sf * st * sp + cf * cp, sf * ct,  //
      cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct;
  return m;
}

/// Direction-cosine matrix of a unit quaternion, inertial → body:
/// Π = (η² − εᵀε) I3 + 2 ε εᵀ − 2 η S(ε) (equals Eq. 32 for the quaternion of the same angles).
template <class Scalar>
[[nodiscard]] Matrix3<Scalar> direction_cosine_matrix(const Quaternion<Scalar>& q) noexcept {
  const Scalar eta = q(0);
  const Vector3<Scalar> eps = q.template tail<3>();
  return (eta * eta - eps.squaredNorm()) * Matrix3<Scalar>::Identity() + Scalar(2) * eps * eps.transpose() -
         Scalar(2) * eta * cross_product_matrix(eps);
}

/// Quaternion kinematics of Eq. (34): dε/dt = ½ [η I3 + S(ε)] ω (34a), dη/dt = −½ εᵀω (34b).
/// Returns dq/dt = [dη/dt; dε/dt] for the body rate ω (rad/s).
template <class Scalar>
[[nodiscard]] EIGEN_ALWAYS_INLINE Quaternion<Scalar> quaternion_rate(const Quaternion<Scalar>& q,
                                                                     const Vector3<Scalar>& omega) noexcept {
  const Scalar eta = q(0);
  const Vector3<Scalar> eps = q.template tail<3>();
  Quaternion<Scalar> dq;
  dq(0) = -Scalar(0.5) * eps.dot(omega);                                    // Eq. (34b)
  dq.template tail<3>() = Scalar(0.5) * (eta * omega + cross(eps, omega));  // Eq. (34a)
  return dq;
}

/// Geodesic metric of Eq. (36), D = 2 arccos|η|, the rotation angle from the identity (0 to π).
/// Evaluated as 2 atan2(‖ε‖, |η|), identical on unit quaternions and accurate near the identity,
/// where arccos loses half its digits; D is exactly 0 at q = ±[1, 0, 0, 0].
template <class Scalar>
[[nodiscard]] Scalar geodesic_distance(const Quaternion<Scalar>& q) noexcept {
  using std::abs;
  using std::atan2;
  return Scalar(2) * atan2(q.template tail<3>().norm(), abs(q(0)));
}

/// Geodesic metric of Eq. (9), D(Π, I3) = 2 arccos(½ sqrt(1 + tr Π)), for a rotation matrix Π.
/// The argument is clamped to [0, 1] against rounding (tr Π ∈ [−1, 3] for a rotation).
template <class Scalar>
[[nodiscard]] Scalar geodesic_distance(const Matrix3<Scalar>& dcm) noexcept {
  using std::acos;
  using std::sqrt;
  const Scalar c = sqrt(std::max(Scalar(0), Scalar(1) + dcm.trace())) / Scalar(2);
  return Scalar(2) * acos(std::min(Scalar(1), c));
}

/// A drifted quaternion scaled back to unit norm (integration error makes ‖q‖ ≠ 1); fails on a
/// zero or non-finite quaternion instead of producing NaN.
template <class Scalar>
[[nodiscard]] Result<Quaternion<Scalar>> normalize_quaternion(const Quaternion<Scalar>& q) noexcept {
  const Scalar n = q.norm();
  if (!detail::all_finite(q) || !(n > Scalar(0))) return Status::zero_quaternion;
  return Quaternion<Scalar>(q / n);
}

/// The quaternion of 3-2-1 Euler angles given in degrees (roll φ, pitch θ, yaw ψ), as scenario
/// files write them.
template <class Scalar>
[[nodiscard]] Quaternion<Scalar> quaternion_from_euler_degrees(const Vector3<Scalar>& degrees) noexcept {
  const Vector3<Scalar> rad = degrees * Constants<Scalar>::radians_per_degree();
  return quaternion_from_euler(Euler321<Scalar>{rad(0), rad(1), rad(2)});
}

/// The Hamilton product a ⊗ b = [a0 b0 − a·b; a0 b + b0 a + a × b] (scalar first). With the
/// kinematics of Eq. (34), q̇ = ½ q ⊗ [0; Ω], a right factor rotates the body axes: q ⊗ p is the
/// attitude of body axes turned by p from those of q.
template <class Scalar>
[[nodiscard]] Quaternion<Scalar> quaternion_product(const Quaternion<Scalar>& a, const Quaternion<Scalar>& b) noexcept {
  const Vector3<Scalar> av = a.template tail<3>(), bv = b.template tail<3>();
  Quaternion<Scalar> p;
  p(0) = a(0) * b(0) - av.dot(bv);
  p.template tail<3>() = a(0) * bv + b(0) * av + cross(av, bv);
  return p;
}

/// The unit quaternion of the rotation vector θ (angle |θ| about θ/|θ|, radians):
/// [cos(|θ|/2); sin(|θ|/2) θ/|θ|], the identity for θ = 0.
template <class Scalar>
[[nodiscard]] Quaternion<Scalar> quaternion_from_rotation_vector(const Vector3<Scalar>& theta) noexcept {
  using std::cos;
  using std::sin;
  const Scalar angle = theta.norm();
  if (!(angle > Scalar(0))) return identity_quaternion<Scalar>();
  Quaternion<Scalar> q;
  q(0) = cos(angle / Scalar(2));
  q.template tail<3>() = (sin(angle / Scalar(2)) / angle) * theta;
  return q;
}

using Euler321d = Euler321<double>;
using Euler321f = Euler321<float>;

}  // namespace nlhinf
