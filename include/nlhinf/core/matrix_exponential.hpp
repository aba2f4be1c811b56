#pragma once
/// @file
/// The matrix exponential and its φ-functions, φ0(M) = e^M, φ_{k+1}(M) = Σ_j M^j/(j + k + 1)!, for
/// small matrices: the one implementation behind the exact discretization of the gust filters
/// (Van Loan, "Computing integrals involving the matrix exponential", IEEE TAC 23(3), 1978:
/// Γ = Δt φ1(AΔt) B), the exponential integrators of nlhinf::sim and the zero-order-hold check of
/// the designs (design/implementation_limits.hpp, dynamic sizes). Allocation-free for fixed sizes,
/// noexcept, <Eigen/Core> only, and built from +, −, × and ÷ alone, so the result does not depend
/// on libm (gust/portable_math.hpp). A setup computation: plain loops, which compile in a fraction
/// of the time of Eigen's product expressions.

#include <array>
#include <cmath>
#include <limits>

#include "nlhinf/core/types.hpp"

namespace nlhinf {

/// φ_0 … φ_K of a matrix M and of M/2.
template <class Scalar, int N, int K>
struct PhiFunctions {
  using Square = Matrix<Scalar, N, N>;
  std::array<Square, K + 1> at_full{};  ///< φ_k(M), k = 0 … K
  std::array<Square, K + 1> at_half{};  ///< φ_k(M/2)
  bool finite = false;                  ///< false when M holds a NaN or infinity (then nothing is computed)
};

/// φ_0 … φ_K of M and of M/2 by scaling and squaring (Skaflestad & Wright, "The scaling and
/// modified squaring method for matrix functions related to the exponential", Appl. Numer. Math.
/// 59, 2009): s ≥ 1 halvings bring Y = M/2^s to ‖Y‖₁ ≤ 1; φ_K(Y) by its degree-18 Taylor
/// polynomial (Horner form; truncation < 1/19! relative); φ_k(Y) = I/k! + Y φ_{k+1}(Y) for
/// k = K − 1, …, 0; then s doublings
///   φ_k(2Z) = 2^−k [φ0(Z) φ_k(Z) + Σ_{j=1..k} φ_j(Z)/(k − j)!],
/// the one before last giving the values at M/2. Halving is exact (powers of two).
template <int K, class Scalar, int N>
[[nodiscard]] PhiFunctions<Scalar, N, K> phi_functions(const Matrix<Scalar, N, N>& m) noexcept {
  static_assert(K >= 0 && K < 16, "phi_functions: 0 <= K < 16");
  using Square = Matrix<Scalar, N, N>;
  PhiFunctions<Scalar, N, K> out;
  if constexpr (N == 0) {
    (void)m;
    out.finite = true;
    return out;
  } else {
    const int n = static_cast<int>(m.rows());  // N, or the runtime size of a dynamic matrix
    Scalar norm(0);                            // ‖M‖₁
    for (int j = 0; j < n; ++j) {
      Scalar column(0);
      for (int i = 0; i < n; ++i) {
        if (!std::isfinite(static_cast<double>(m(i, j)))) return out;
        column += m(i, j) < Scalar(0) ? -m(i, j) : m(i, j);
      }
      norm = column > norm ? column : norm;
    }
    int s = 1;
    Scalar scale = Scalar(0.5);
    while (norm * scale > Scalar(1) && s < 2100) {  // 2100 > every finite exponent
      scale *= Scalar(0.5);
      ++s;
    }
    const auto multiply = [n](const Square& a, const Square& b, Square& product) noexcept {
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          Scalar sum(0);
          for (int k = 0; k < n; ++k) sum += a(i, k) * b(k, j);
          product(i, j) = sum;
        }
    };
    Square y = Square::Zero(n, n), t = Square::Zero(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) y(i, j) = m(i, j) * scale;
    std::array<Scalar, K + 1> factorial{};  // k!
    factorial[0] = Scalar(1);
    for (int k = 1; k <= K; ++k) factorial[k] = factorial[k - 1] * Scalar(k);
    std::array<Square, K + 1>& phi = out.at_full;  // φ_k(Y), doubled in place
    for (Square& f : phi) f = Square::Zero(n, n);  // sizes the dynamic case
    constexpr int degree = 18;
    // φ_K(Y) = (1/K!) (I + Y/(K + 1) (I + Y/(K + 2) (… (I + Y/(K + degree))))).
    phi[K] = Square::Identity(n, n);
    for (int j = degree; j >= 1; --j) {
      multiply(y, phi[K], t);
      for (int i = 0; i < n; ++i)
        for (int l = 0; l < n; ++l) phi[K](i, l) = (i == l ? Scalar(1) : Scalar(0)) + t(i, l) / Scalar(j + K);
    }
    for (int i = 0; i < n; ++i)
      for (int l = 0; l < n; ++l) phi[K](i, l) /= factorial[K];
    for (int k = K - 1; k >= 0; --k) {  // φ_k(Y) = I/k! + Y φ_{k+1}(Y)
      multiply(y, phi[k + 1], t);
      for (int i = 0; i < n; ++i)
        for (int l = 0; l < n; ++l) phi[k](i, l) = (i == l ? Scalar(1) / factorial[k] : Scalar(0)) + t(i, l);
    }
    std::array<Square, K + 1> old{};
    for (int step = 0; step < s; ++step) {
      if (step + 1 == s) out.at_half = phi;
      old = phi;
      for (int k = K; k >= 0; --k) {
        multiply(old[0], old[k], t);
        for (int j = 1; j <= k; ++j)
          for (int i = 0; i < n; ++i)
            for (int l = 0; l < n; ++l) t(i, l) += old[j](i, l) / factorial[k - j];
        for (int i = 0; i < n; ++i)
          for (int l = 0; l < n; ++l) phi[k](i, l) = t(i, l) / Scalar(1 << k);
      }
    }
    out.finite = true;
    return out;
  }
}

/// e^X for a square X (φ0 of phi_functions); a matrix of NaN when X is not finite.
template <class Scalar, int N>
[[nodiscard]] Matrix<Scalar, N, N> matrix_exponential(const Matrix<Scalar, N, N>& x) noexcept {
  const PhiFunctions<Scalar, N, 0> phi = phi_functions<0>(x);
  if (!phi.finite) return Matrix<Scalar, N, N>::Constant(x.rows(), x.cols(), std::numeric_limits<Scalar>::quiet_NaN());
  return phi.at_full[0];
}

/// Φ and Γ of the held-input discretization: with n constant on [kΔt, (k+1)Δt),
/// x((k+1)Δt) = Φ x(kΔt) + Γ n_k exactly.
template <class Scalar, int N, int M>
struct HeldInputDiscretization {
  Matrix<Scalar, N, N> phi;    ///< Φ = e^{AΔt}
  Matrix<Scalar, N, M> gamma;  ///< Γ = ∫₀^Δt e^{Aτ} dτ B = Δt φ1(AΔt) B
};

/// The exact discretization of ẋ = A x + B n for n held over Δt = `sample_time` (Van Loan 1978,
/// Theorem 1 with C = 0, through φ1); NaN when A Δt is not finite.
template <class Scalar, int N, int M>
[[nodiscard]] HeldInputDiscretization<Scalar, N, M> discretize_held_input(const Matrix<Scalar, N, N>& a,
                                                                          const Matrix<Scalar, N, M>& b,
                                                                          Scalar sample_time) noexcept {
  const PhiFunctions<Scalar, N, 1> phi = phi_functions<1>(Matrix<Scalar, N, N>(a * sample_time));
  HeldInputDiscretization<Scalar, N, M> d;
  if (!phi.finite) {
    d.phi.setConstant(a.rows(), a.cols(), std::numeric_limits<Scalar>::quiet_NaN());
    d.gamma.setConstant(b.rows(), b.cols(), std::numeric_limits<Scalar>::quiet_NaN());
    return d;
  }
  d.phi = phi.at_full[0];
  d.gamma = sample_time * (phi.at_full[1] * b);
  return d;
}

}  // namespace nlhinf
