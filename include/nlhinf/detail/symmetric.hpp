#pragma once
/// @file
/// Eigenvalues (and, on request, eigenvectors) of small fixed-size symmetric matrices: cyclic
/// Jacobi rotations, in place on a fixed-size copy (no heap). For the 3×3 to 9×9 certificates of
/// the paper this is as fast as a tridiagonal QR solver, far cheaper to compile, and accurate to a
/// few ulps relative to each eigenvalue's own scale on graded matrices (Demmel & Veselić 1992),
/// which matters in physical units where the blocks of a certificate differ by ten orders of
/// magnitude. The eigenvectors serve where a derivative of an eigenvalue is needed: for a simple
/// eigenvalue λ of M(p) with unit eigenvector v, ∂λ/∂p = vᵀ (∂M/∂p) v (Hellmann–Feynman).

#include <Eigen/Core>

#include <cmath>
#include <limits>

#include "nlhinf/detail/finite.hpp"

namespace nlhinf::detail {

/// Eigen-decomposition A = V diag(values) Vᵀ of a symmetric N×N matrix: values ascending, the
/// orthonormal eigenvectors in the columns of V in the same order.
template <class Scalar, int N>
struct SymmetricEigenSystem {
  Eigen::Matrix<Scalar, N, 1> values;   ///< ascending; NaN when the input held a NaN or infinity
  Eigen::Matrix<Scalar, N, N> vectors;  ///< column j belongs to values(j) (identity when not asked for)
};

/// The cyclic Jacobi method on the upper triangle of m; with `with_vectors` the rotations are
/// accumulated into V. Non-finite input gives NaN values (and identity vectors).
template <bool with_vectors, class Derived>
[[nodiscard]] SymmetricEigenSystem<typename Derived::Scalar, Derived::RowsAtCompileTime> jacobi_eigen(
    const Eigen::MatrixBase<Derived>& m) noexcept {
  using Scalar = typename Derived::Scalar;
  constexpr int N = Derived::RowsAtCompileTime;
  static_assert(N != Eigen::Dynamic && N == Derived::ColsAtCompileTime, "fixed-size square matrices only");
  using std::abs;
  using std::sqrt;
  SymmetricEigenSystem<Scalar, N> out;
  out.vectors.setIdentity();
  if (!all_finite(m)) {
    out.values.setConstant(std::numeric_limits<Scalar>::quiet_NaN());
    return out;
  }
  Eigen::Matrix<Scalar, N, N> a;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i <= j; ++i) a(i, j) = a(j, i) = m(i, j);
  const Scalar eps = std::numeric_limits<Scalar>::epsilon();
  // Quadratic convergence: a handful of sweeps suffice; 64 is a guard, never reached in practice.
  for (int sweep = 0; sweep < 64; ++sweep) {
    bool rotated = false;
    for (int p = 0; p < N - 1; ++p) {
      for (int q = p + 1; q < N; ++q) {
        const Scalar apq = a(p, q);
        // Negligible relative to the diagonal it couples (relative-accuracy criterion).
        if (abs(apq) <= eps * sqrt(abs(a(p, p)) * abs(a(q, q)))) {
          a(p, q) = a(q, p) = Scalar(0);
          continue;
        }
        rotated = true;
        const Scalar theta = (a(q, q) - a(p, p)) / (Scalar(2) * apq);
        const Scalar t = abs(theta) > Scalar(1) / eps ? Scalar(1) / (Scalar(2) * theta)
                                                      : (theta >= Scalar(0) ? Scalar(1) : Scalar(-1)) /
                                                            (abs(theta) + sqrt(theta * theta + Scalar(1)));
        const Scalar c = Scalar(1) / sqrt(t * t + Scalar(1));
        const Scalar s = t * c;
        const Scalar tau = s / (Scalar(1) + c);
        a(p, p) -= t * apq;
        a(q, q) += t * apq;
        a(p, q) = a(q, p) = Scalar(0);
        for (int r = 0; r < N; ++r) {
          if (r != p && r != q) {
            const Scalar g = a(r, p), h = a(r, q);
            a(r, p) = a(p, r) = g - s * (h + g * tau);
            a(r, q) = a(q, r) = h + s * (g - h * tau);
          }
          if constexpr (with_vectors) {  // accumulate V ← V R(p, q)
            const Scalar g = out.vectors(r, p), h = out.vectors(r, q);
            out.vectors(r, p) = g - s * (h + g * tau);
            out.vectors(r, q) = h + s * (g - h * tau);
          }
        }
      }
    }
    if (!rotated) break;
  }
  out.values = a.diagonal();
  // Insertion sort of the values (carrying the vectors along): N ≤ 9.
  for (int i = 1; i < N; ++i) {
    const Scalar value = out.values(i);
    [[maybe_unused]] const Eigen::Matrix<Scalar, N, 1> column = out.vectors.col(i);
    int j = i - 1;
    while (j >= 0 && out.values(j) > value) {
      out.values(j + 1) = out.values(j);
      if constexpr (with_vectors) out.vectors.col(j + 1) = out.vectors.col(j);
      --j;
    }
    out.values(j + 1) = value;
    if constexpr (with_vectors) out.vectors.col(j + 1) = column;
  }
  return out;
}

/// Ascending eigenvalues of a symmetric matrix (the upper triangle is read); NaN for non-finite input.
template <class Derived>
[[nodiscard]] Eigen::Matrix<typename Derived::Scalar, Derived::RowsAtCompileTime, 1> symmetric_eigenvalues(
    const Eigen::MatrixBase<Derived>& m) noexcept {
  return jacobi_eigen<false>(m).values;
}

/// Eigenvalues (ascending) and orthonormal eigenvectors of a symmetric matrix.
template <class Derived>
[[nodiscard]] SymmetricEigenSystem<typename Derived::Scalar, Derived::RowsAtCompileTime> symmetric_eigen_system(
    const Eigen::MatrixBase<Derived>& m) noexcept {
  return jacobi_eigen<true>(m);
}

/// Largest eigenvalue λmax of a symmetric matrix; NaN if the matrix holds a NaN or infinity.
template <class Derived>
[[nodiscard]] typename Derived::Scalar largest_eigenvalue(const Eigen::MatrixBase<Derived>& m) noexcept {
  const auto values = symmetric_eigenvalues(m);
  return values(values.size() - 1);
}

}  // namespace nlhinf::detail
