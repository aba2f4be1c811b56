#pragma once
/// @file
/// Readable certificates of the matrix inequalities the paper reduces each HJPDI to: the matrix,
/// its largest eigenvalue, and the Schur-complement test of Eq. (10).

#include <cmath>
#include <limits>

#include "nlhinf/core/types.hpp"
#include "nlhinf/detail/symmetric.hpp"

namespace nlhinf {

namespace detail {
/// L⁻¹ B where A = L Lᵀ is the Cholesky factorization of a symmetric positive definite A
/// (lower triangle of A read). Small fixed sizes; no pivoting needed for A ≻ 0.
template <class Scalar, int K, int R>
[[nodiscard]] Matrix<Scalar, K, R> cholesky_left_solve(const Matrix<Scalar, K, K>& a,
                                                       const Matrix<Scalar, K, R>& b) noexcept {
  using std::sqrt;
  Matrix<Scalar, K, K> l = Matrix<Scalar, K, K>::Zero();
  for (int j = 0; j < K; ++j) {
    Scalar d = a(j, j);
    for (int k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
    l(j, j) = sqrt(d);
    for (int i = j + 1; i < K; ++i) {
      Scalar v = a(i, j);
      for (int k = 0; k < j; ++k) v -= l(i, k) * l(j, k);
      l(i, j) = v / l(j, j);
    }
  }
  Matrix<Scalar, K, R> y = b;  // forward substitution, column by column
  for (int c = 0; c < R; ++c)
    for (int i = 0; i < K; ++i) {
      for (int k = 0; k < i; ++k) y(i, c) -= l(i, k) * y(k, c);
      y(i, c) /= l(i, i);
    }
  return y;
}
}  // namespace detail

/// A symmetric certificate matrix M and λmax(M). The HJPDI holds for every state ≠ 0 when
/// λmax(M) < 0 (Eqs. 28, 42); λmax is NaN if M holds a NaN.
template <class Scalar, int N>
struct Certificate {
  Matrix<Scalar, N, N> matrix;
  Scalar lambda_max;

  /// M ≺ 0, i.e. λmax(M) < 0 (false for NaN).
  [[nodiscard]] bool negative_definite() const noexcept { return lambda_max < Scalar(0); }
};

/// λmax of a symmetric matrix, packaged with the matrix.
template <class Scalar, int N>
[[nodiscard]] Certificate<Scalar, N> make_certificate(const Matrix<Scalar, N, N>& m) noexcept {
  return Certificate<Scalar, N>{m, detail::largest_eigenvalue(m)};
}

/// λmax of a certificate as the maximum of a few smooth pieces ("groups"), each with its gradient
/// in the gains (Cσ, Cω, Cωε): λmax is not differentiable where two eigenvalues cross, and the
/// paper's certificates have repeated eigenvalues by construction (M11 = a I3, A22 = e I3, ...);
/// each mode's structure separates them exactly (its certificate_groups()). What makes a
/// gradient-based gain design well posed (nlhinf::design).
template <class Scalar>
struct CertificateGroups {
  static constexpr int capacity = 3;
  int count = 0;                               ///< number of groups (1 to 3)
  Scalar value[capacity] = {};                 ///< each group's eigenvalue
  Scalar gradient[capacity][3] = {};           ///< ∂value[i]/∂(Cσ, Cω, Cωε)[j]
  bool simple[capacity] = {true, true, true};  ///< false: numerically multiple eigenvalue (cluster-mean gradient)

  /// λmax of the certificate = the largest group (NaN if any group is NaN).
  [[nodiscard]] Scalar lambda_max() const noexcept {
    Scalar m = -std::numeric_limits<Scalar>::infinity();
    for (int i = 0; i < count; ++i) {
      if (value[i] != value[i]) return value[i];
      if (value[i] > m) m = value[i];
    }
    return m;
  }
  /// Appends a group: its value and gradient in (Cσ, Cω, Cωε).
  void add(Scalar v, Scalar d_sigma, Scalar d_omega, Scalar d_omega_eps, bool is_simple = true) noexcept {
    const int i = count++;
    value[i] = v;
    gradient[i][0] = d_sigma;
    gradient[i][1] = d_omega;
    gradient[i][2] = d_omega_eps;
    simple[i] = is_simple;
  }
};

/// Outcome of the Schur-complement test of Eq. (10) on [[M11, M12], [M12ᵀ, M22]].
template <class Scalar>
struct SchurComplementTest {
  Scalar lambda_max_leading;     ///< λmax(M11)
  Scalar lambda_max_complement;  ///< λmax(M22 − M12ᵀ M11⁻¹ M12); NaN when M11 is not ≺ 0
  /// Eq. (10): M ≺ 0 ⇔ M11 ≺ 0 and M22 − M12ᵀ M11⁻¹ M12 ≺ 0.
  [[nodiscard]] bool negative_definite() const noexcept {
    return lambda_max_leading < Scalar(0) && lambda_max_complement < Scalar(0);
  }
};

/// Eq. (10) with M11 the leading K×K block of the symmetric N×N matrix m.
template <int K, class Scalar, int N>
[[nodiscard]] SchurComplementTest<Scalar> schur_complement_test(const Matrix<Scalar, N, N>& m) noexcept {
  static_assert(K > 0 && K < N, "the leading block must be a proper sub-block");
  constexpr int R = N - K;
  const Matrix<Scalar, K, K> m11 = m.template topLeftCorner<K, K>();
  const Matrix<Scalar, K, R> m12 = m.template topRightCorner<K, R>();
  const Matrix<Scalar, R, R> m22 = m.template bottomRightCorner<R, R>();
  SchurComplementTest<Scalar> t{detail::largest_eigenvalue(m11), std::numeric_limits<Scalar>::quiet_NaN()};
  if (t.lambda_max_leading < Scalar(0)) {
    // M11 ≺ 0, so −M11 = L Lᵀ (Cholesky) and M12ᵀ M11⁻¹ M12 = −(L⁻¹M12)ᵀ(L⁻¹M12).
    const Matrix<Scalar, K, R> y = detail::cholesky_left_solve<Scalar, K, R>(-m11, m12);
    const Matrix<Scalar, R, R> complement = m22 + y.transpose() * y;
    t.lambda_max_complement = detail::largest_eigenvalue(complement);
  }
  return t;
}

}  // namespace nlhinf
