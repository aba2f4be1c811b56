#pragma once
/// @file
/// The cross-product matrix S(K) of Definition 2.

#include "nlhinf/core/types.hpp"

namespace nlhinf {

/// Cross-product matrix of Eq. (7): S(K) J = K × J.
///   S(K) = [[0, -k3, k2], [k3, 0, -k1], [-k2, k1, 0]]
/// Properties (8a)-(8f) hold; ‖S(K)‖₂ = ‖K‖ (8f) uses the spectral norm.
template <class Derived>
[[nodiscard]] Matrix3<typename Derived::Scalar> cross_product_matrix(const Eigen::MatrixBase<Derived>& k) noexcept {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(Derived, 3)
  using Scalar = typename Derived::Scalar;
  Matrix3<Scalar> s;
  s << Scalar(0), -k(2), k(1),  //
      k(2), Scalar(0), -k(0),   //
      -k(1), k(0), Scalar(0);
  return s;
}

/// K × J = S(K) J (Eq. 7), written out so the core needs only <Eigen/Core>. The one cross product
/// of nlhinf: every equation that has one (Eqs. 12, 14, 34, 56) calls this. Always inlined (gcc
/// otherwise keeps it out of line, which doubled the cost of the closed-loop right-hand side).
template <class DerivedK, class DerivedJ>
[[nodiscard]] EIGEN_ALWAYS_INLINE Vector3<typename DerivedK::Scalar> cross(
    const Eigen::MatrixBase<DerivedK>& k_in, const Eigen::MatrixBase<DerivedJ>& j_in) noexcept {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(DerivedK, 3)
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(DerivedJ, 3)
  using Scalar = typename DerivedK::Scalar;
  // Expressions (e.g. I_M ω) are evaluated once; plain vectors are read in place (a copy of them
  // made gcc spill both to the stack, +90 % on the closed-loop right-hand side).
  const auto& k = k_in.derived().eval();
  const auto& j = j_in.derived().eval();
  return Vector3<Scalar>(k(1) * j(2) - k(2) * j(1), k(2) * j(0) - k(0) * j(2), k(0) * j(1) - k(1) * j(0));
}

}  // namespace nlhinf
