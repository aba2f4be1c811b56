#pragma once
/// @file
/// A small fixed-size matrix exponential (scaling and squaring with a Taylor approximant) and the
/// exact discretization of ẋ = A x + B n for an input n held constant over each sample interval
/// (Van Loan, "Computing integrals involving the matrix exponential", IEEE TAC 23(3), 1978).
/// Allocation-free, noexcept, <Eigen/Core> only, and built from +, −, × and ÷ alone, so the result
/// does not depend on libm (see gust/portable_math.hpp).

#include <limits>

#include "nlhinf/core/types.hpp"
#include "nlhinf/detail/finite.hpp"

namespace nlhinf {

/// e^X for a fixed-size square X.
///
/// Scaling and squaring (Moler & Van Loan, "Nineteen dubious ways ...", SIAM Rev. 2003, method 3):
/// s halvings bring ‖X/2^s‖₁ ≤ 1, then the degree-18 Taylor polynomial T(Y) = Σ_{k≤18} Y^k/k!
/// (Horner form; truncation ≤ Σ_{k≥19} 1/k! < 9e-18, i.e. < 2.5e-17 relative since
/// ‖e^Y‖ ≥ 1/‖e^{−Y}‖ ≥ e^{−1}), then
/// e^X = T(Y)^{2^s}. Halving is exact (powers of two). A non-finite X gives a matrix of NaN.
template <class Scalar, int N>
[[nodiscard]] Matrix<Scalar, N, N> matrix_exponential(const Matrix<Scalar, N, N>& x) noexcept {
  using M = Matrix<Scalar, N, N>;
  if (!detail::all_finite(x)) return M::Constant(std::numeric_limits<Scalar>::quiet_NaN());
  Scalar norm = x.cwiseAbs().colwise().sum().maxCoeff();  // ‖X‖₁
  int squarings = 0;
  Scalar scale = Scalar(1);
  while (norm * scale > Scalar(1) && squarings < 2100) {  // 2100 > every finite exponent
    scale *= Scalar(0.5);
    ++squarings;
  }
  const M y = x * scale;
  constexpr int degree = 18;
  // T = I + Y(I + Y/2 (I + Y/3 (… (I + Y/18)))).
  M t = M::Identity() + y / Scalar(degree);
  for (int k = degree - 1; k >= 1; --k) {
    const M yt = y * t;
    t = M::Identity() + yt / Scalar(k);
  }
  for (int i = 0; i < squarings; ++i) {
    const M t2 = t * t;
    t = t2;
  }
  return t;
}

/// Φ and Γ of the held-input discretization: with n constant on [kΔt, (k+1)Δt),
/// x((k+1)Δt) = Φ x(kΔt) + Γ n_k exactly.
template <class Scalar, int N, int M>
struct HeldInputDiscretization {
  Matrix<Scalar, N, N> phi;    ///< Φ = e^{AΔt}
  Matrix<Scalar, N, M> gamma;  ///< Γ = ∫₀^Δt e^{Aτ} dτ B
};

/// Van Loan (1978), Theorem 1 with C = 0: exp([[A, B], [0, 0]] Δt) = [[Φ, Γ], [0, I]].
template <class Scalar, int N, int M>
[[nodiscard]] HeldInputDiscretization<Scalar, N, M> discretize_held_input(const Matrix<Scalar, N, N>& a,
                                                                          const Matrix<Scalar, N, M>& b,
                                                                          Scalar sample_time) noexcept {
  Matrix<Scalar, N + M, N + M> block = Matrix<Scalar, N + M, N + M>::Zero();
  block.template topLeftCorner<N, N>() = a * sample_time;
  block.template topRightCorner<N, M>() = b * sample_time;
  const Matrix<Scalar, N + M, N + M> e = matrix_exponential(block);
  HeldInputDiscretization<Scalar, N, M> d;
  d.phi = e.template topLeftCorner<N, N>();
  d.gamma = e.template topRightCorner<N, M>();
  return d;
}

}  // namespace nlhinf
