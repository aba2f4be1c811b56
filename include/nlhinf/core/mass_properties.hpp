#pragma once
/// @file
/// Mass, inertia tensor I_M and the derived quantities the control laws use (‖I_M‖, r_g).

#include <cmath>
#include <limits>

#include "nlhinf/core/status.hpp"
#include "nlhinf/core/types.hpp"
#include "nlhinf/detail/finite.hpp"
#include "nlhinf/detail/symmetric.hpp"

namespace nlhinf {

/// Moments and products of inertia as printed in aircraft data (slug·ft² or kg·m²).
/// The products enter I_M with a minus sign (ERRATA 9): I_M[0][2] = −I_xz.
template <class Scalar>
struct InertiaComponents {
  Scalar xx{}, yy{}, zz{};
  Scalar xy{}, xz{}, yz{};
};

/// I_M of Eq. (13): [[Ixx, −Ixy, −Ixz], [−Ixy, Iyy, −Iyz], [−Ixz, −Iyz, Izz]] (ERRATA 9).
template <class Scalar>
[[nodiscard]] Matrix3<Scalar> inertia_matrix(const InertiaComponents<Scalar>& c) noexcept {
  Matrix3<Scalar> m;
  m << c.xx, -c.xy, -c.xz,  //
      -c.xy, c.yy, -c.yz,   //
      -c.xz, -c.yz, c.zz;
  return m;
}

namespace detail {
/// Inverse of a 3×3 matrix by cofactors (what Eigen does for fixed 3×3, without <Eigen/LU>).
template <class Scalar>
[[nodiscard]] Matrix3<Scalar> inverse3(const Matrix3<Scalar>& m) noexcept {
  Matrix3<Scalar> cof;
  cof(0, 0) = m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1);
  cof(0, 1) = m(1, 2) * m(2, 0) - m(1, 0) * m(2, 2);
  cof(0, 2) = m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0);
  cof(1, 0) = m(0, 2) * m(2, 1) - m(0, 1) * m(2, 2);
  cof(1, 1) = m(0, 0) * m(2, 2) - m(0, 2) * m(2, 0);
  cof(1, 2) = m(0, 1) * m(2, 0) - m(0, 0) * m(2, 1);
  cof(2, 0) = m(0, 1) * m(1, 2) - m(0, 2) * m(1, 1);
  cof(2, 1) = m(0, 2) * m(1, 0) - m(0, 0) * m(1, 2);
  cof(2, 2) = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
  const Scalar det = m.row(0).dot(cof.row(0));
  return cof.transpose() / det;
}
}  // namespace detail

/// The rule a mass obeys: finite (non_finite_input) and > 0 (non_positive_mass).
template <class Scalar>
[[nodiscard]] Status validate_mass(Scalar mass) noexcept {
  if (!detail::is_finite(mass)) return Status::non_finite_input;
  if (!(mass > Scalar(0))) return Status::non_positive_mass;
  return Status::ok;
}

/// Validated mass properties: mass m_s > 0 and I_M symmetric positive definite.
/// Construct with MassProperties::create, which never fails silently.
template <class Scalar>
class MassProperties {
 public:
  /// Unit mass and unit inertia (a valid vehicle).
  MassProperties() noexcept
      : mass_(1), inertia_(Matrix3<Scalar>::Identity()), inertia_inverse_(Matrix3<Scalar>::Identity()),
        inertia_norm_(1) {}

  /// Validates mass > 0 and I_M = I_Mᵀ ≻ 0 (symmetry to a relative 64 ε, as data is rounded), and
  /// refuses an I_M whose smallest eigenvalue is below conditioning_limit() times its largest
  /// (inertia_ill_conditioned: I_M⁻¹ would be rounding noise).
  [[nodiscard]] static Result<MassProperties> create(Scalar mass, const Matrix3<Scalar>& inertia) noexcept {
    if (const Status s = validate_mass(mass); s != Status::ok) return s;
    if (!detail::all_finite(inertia)) return Status::non_finite_input;
    const Scalar scale = inertia.cwiseAbs().maxCoeff();
    const Scalar asymmetry = (inertia - inertia.transpose()).cwiseAbs().maxCoeff();
    if (asymmetry > Scalar(64) * std::numeric_limits<Scalar>::epsilon() * scale) return Status::inertia_not_symmetric;
    const Matrix3<Scalar> symmetric = Scalar(0.5) * (inertia + inertia.transpose());
    const Vector3<Scalar> eig = detail::symmetric_eigenvalues(symmetric);
    if (!(eig(0) > Scalar(0))) return Status::inertia_not_positive_definite;
    if (!(eig(0) > conditioning_limit() * eig(2))) return Status::inertia_ill_conditioned;
    MassProperties m;
    m.mass_ = mass;
    m.inertia_ = symmetric;
    m.inertia_inverse_ = detail::inverse3(symmetric);
    m.inertia_norm_ = eig(2);
    return m;
  }

  /// The smallest ratio of I_M's smallest to largest eigenvalue create() accepts: 16 ε.
  [[nodiscard]] static constexpr Scalar conditioning_limit() noexcept {
    return Scalar(16) * std::numeric_limits<Scalar>::epsilon();
  }

  /// From printed moments and products of inertia (ERRATA 9 sign convention).
  [[nodiscard]] static Result<MassProperties> create(Scalar mass, const InertiaComponents<Scalar>& c) noexcept {
    return create(mass, inertia_matrix(c));
  }

  /// m_s.
  [[nodiscard]] Scalar mass() const noexcept { return mass_; }
  /// I_M (symmetric positive definite).
  [[nodiscard]] const Matrix3<Scalar>& inertia() const noexcept { return inertia_; }
  /// I_M⁻¹.
  [[nodiscard]] const Matrix3<Scalar>& inertia_inverse() const noexcept { return inertia_inverse_; }
  /// ‖I_M‖: the spectral norm = largest eigenvalue (ERRATA 8; F-16: 63 118 slug·ft²).
  [[nodiscard]] Scalar inertia_norm() const noexcept { return inertia_norm_; }
  /// Radius of gyration r_g = sqrt(‖I_M‖ / m_s), the reference length of Sec. VII.B.
  [[nodiscard]] Scalar radius_of_gyration() const noexcept {
    using std::sqrt;
    return sqrt(inertia_norm_ / mass_);
  }

 private:
  Scalar mass_;
  Matrix3<Scalar> inertia_;
  Matrix3<Scalar> inertia_inverse_;
  Scalar inertia_norm_;
};

using InertiaComponentsd = InertiaComponents<double>;
using InertiaComponentsf = InertiaComponents<float>;
using MassPropertiesd = MassProperties<double>;
using MassPropertiesf = MassProperties<float>;

}  // namespace nlhinf
