#pragma once
/// @file
/// The stabilizing solution of the continuous algebraic Riccati equation
///
///     Aᵀ X + X A + X R X + Q = 0,   A + R X Hurwitz,
///
/// with R symmetric of either sign: R = −B R_u⁻¹ Bᵀ for LQR, R = γ⁻² B1 B1ᵀ − ρu⁻² B2 B2ᵀ for the
/// state-feedback H∞ problem: what the linear designs at the trim (LQR, linear H∞) are computed
/// with.
///
/// Method. The stabilizing solution spans the stable invariant subspace of the Hamiltonian
/// H = [A, R; −Q, −Aᵀ]: [I; X] H-invariant with the eigenvalues of A + R X. That subspace is the
/// null space of sign(H) + I, and sign(H) is the limit of Newton's iteration Z ← (c Z + (c Z)⁻¹)/2
/// with determinant scaling c = |det Z|^(−1/2n) (Byers, R., "Solving the algebraic Riccati
/// equation with the matrix sign function", Linear Algebra Appl. 85, 1987): with W = sign(H),
/// [W12; W22 + I] X = −[W11 + I; W21], solved by least squares. The result is refined by Newton's
/// method on the equation itself (Kleinman: each step a Lyapunov equation
/// (A + RX)ᵀ Δ + Δ (A + RX) = −residual, solved through its Kronecker form), which restores the
/// digits the sign iteration loses near the imaginary axis. No stabilizing solution exists when H
/// has an eigenvalue on the imaginary axis: the sign iteration then does not converge, or the
/// result leaves A + R X unstable, and the status says so.
///
/// Part of nlhinf::design: Eigen only (dense, dynamic sizes: it allocates), never throws.

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>

#include <cmath>
#include <limits>

#include "nlhinf/design/channel_crossovers.hpp"

namespace nlhinf {

/// How a Riccati solve ended.
enum class RiccatiStatus {
  ok = 0,             ///< X found: residual small, A + R X Hurwitz
  invalid_input,      ///< sizes differ, an entry is not finite, or n = 0
  no_stabilizing,     ///< the Hamiltonian has eigenvalues on (or numerically at) the imaginary axis
  singular_subspace,  ///< the stable subspace is not a graph [I; X] (its top block is singular)
};

/// A short English description, for messages.
[[nodiscard]] constexpr const char* describe(RiccatiStatus status) noexcept {
  switch (status) {
    case RiccatiStatus::ok: return "ok";
    case RiccatiStatus::invalid_input: return "the Riccati data are invalid (sizes, non-finite entries)";
    case RiccatiStatus::no_stabilizing:
      return "no stabilizing solution: the Hamiltonian matrix has eigenvalues on the imaginary axis";
    case RiccatiStatus::singular_subspace:
      return "no stabilizing solution: the stable invariant subspace of the Hamiltonian is not a graph";
  }
  return "unknown Riccati status";
}

/// The solution and how good it is.
struct RiccatiSolution {
  RiccatiStatus status = RiccatiStatus::invalid_input;
  Eigen::MatrixXd x;  ///< symmetric n × n (empty for invalid input)
  /// ‖AᵀX + XA + XRX + Q‖_F / (‖Q‖_F + 2‖A‖_F‖X‖_F + ‖R‖_F‖X‖_F²): the backward error.
  double residual = std::numeric_limits<double>::quiet_NaN();
  /// max Re λ(A + R X): < 0 for the stabilizing solution.
  double closed_loop_abscissa = std::numeric_limits<double>::quiet_NaN();
  int sign_iterations = 0;     ///< Newton steps of the sign function
  int newton_refinements = 0;  ///< Newton steps on the Riccati equation
  [[nodiscard]] bool ok() const noexcept { return status == RiccatiStatus::ok; }
};

namespace detail {

/// AᵀX + XA + XRX + Q.
[[nodiscard]] inline Eigen::MatrixXd riccati_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& r,
                                                      const Eigen::MatrixXd& q, const Eigen::MatrixXd& x) {
  return a.transpose() * x + x * a + x * r * x + q;
}

/// The solution Δ of Fᵀ Δ + Δ F = −E through (I ⊗ Fᵀ + Fᵀ ⊗ I) vec Δ = −vec E; false when that
/// matrix is singular (F has eigenvalues λ_i + λ_j = 0).
[[nodiscard]] inline bool solve_lyapunov(const Eigen::MatrixXd& f, const Eigen::MatrixXd& e, Eigen::MatrixXd& delta) {
  const Eigen::Index n = f.rows();
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n * n, n * n);
  const Eigen::MatrixXd ft = f.transpose();
  // vec(Fᵀ Δ) = (I ⊗ Fᵀ) vec Δ, vec(Δ F) = (Fᵀ ⊗ I) vec Δ (column-major vec).
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index l = 0; l < n; ++l) {
        k(j * n + i, j * n + l) += ft(i, l);
        k(j * n + i, l * n + i) += f(l, j);
      }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(k);
  if (!lu.isInvertible()) return false;
  const Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(e.data(), n * n);
  const Eigen::VectorXd v = lu.solve(rhs);
  delta = Eigen::Map<const Eigen::MatrixXd>(v.data(), n, n);
  delta = (0.5 * (delta + delta.transpose())).eval();  // eval: delta aliases its transpose
  return delta.allFinite();
}

/// max Re λ(m); NaN when the eigenvalues cannot be computed.
[[nodiscard]] inline double abscissa_of(const Eigen::MatrixXd& m) {
  HamiltonianEigenvalues values;
  if (!real_matrix_eigenvalues(m, values)) return std::numeric_limits<double>::quiet_NaN();
  return values.real().maxCoeff();
}

}  // namespace detail

/// The stabilizing solution of Aᵀ X + X A + X R X + Q = 0 (see the file comment). Q and R are
/// read through their symmetric parts. n ≤ analysis::max_loop_states.
[[nodiscard]] inline RiccatiSolution solve_riccati(const Eigen::MatrixXd& a, const Eigen::MatrixXd& r,
                                                   const Eigen::MatrixXd& q) {
  RiccatiSolution out;
  const Eigen::Index n = a.rows();
  if (n < 1 || n > analysis::max_loop_states || a.cols() != n || r.rows() != n || r.cols() != n || q.rows() != n ||
      q.cols() != n || !a.allFinite() || !r.allFinite() || !q.allFinite())
    return out;
  const Eigen::MatrixXd rs = 0.5 * (r + r.transpose()), qs = 0.5 * (q + q.transpose());
  const Eigen::Index m = 2 * n;
  Eigen::MatrixXd z(m, m);
  z << a, rs, -qs, -a.transpose();
  // Newton's iteration for sign(H), determinant-scaled until it settles, then plain.
  constexpr int max_iterations = 100;
  bool converged = false, scaled = true;
  for (int k = 0; k < max_iterations && !converged; ++k) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(z);
    const double log_det = lu.matrixLU().diagonal().array().abs().log().sum();
    if (!std::isfinite(log_det)) {  // singular: an eigenvalue at 0 (on the axis)
      out.status = RiccatiStatus::no_stabilizing;
      out.sign_iterations = k;
      return out;
    }
    const double c = scaled ? std::exp(-log_det / static_cast<double>(m)) : 1.0;
    const Eigen::MatrixXd next = 0.5 * (c * z + lu.inverse() / c);
    if (!next.allFinite()) {
      out.status = RiccatiStatus::no_stabilizing;
      out.sign_iterations = k + 1;
      return out;
    }
    const double change = (next - z).lpNorm<1>(), size = next.lpNorm<1>();
    if (change <= 1e-2 * size) scaled = false;  // near the limit scaling only slows the quadratic phase
    converged = change <= 1e-13 * size;
    z = next;
    out.sign_iterations = k + 1;
  }
  const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd lhs(m, n), rhs(m, n);
  lhs << z.topRightCorner(n, n), z.bottomRightCorner(n, n) + id;
  rhs << -(z.topLeftCorner(n, n) + id), -z.bottomLeftCorner(n, n);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(lhs);
  if (qr.rank() < n) {
    out.status = converged ? RiccatiStatus::singular_subspace : RiccatiStatus::no_stabilizing;
    return out;
  }
  Eigen::MatrixXd x = qr.solve(rhs);
  x = (0.5 * (x + x.transpose())).eval();
  // Newton on the equation, while it reduces the residual.
  Eigen::MatrixXd residual = detail::riccati_residual(a, rs, qs, x);
  for (int k = 0; k < 8 && x.allFinite(); ++k) {
    Eigen::MatrixXd delta;
    if (!detail::solve_lyapunov(a + rs * x, residual, delta)) break;
    const Eigen::MatrixXd candidate = x + delta;
    const Eigen::MatrixXd candidate_residual = detail::riccati_residual(a, rs, qs, candidate);
    if (!(candidate_residual.norm() < residual.norm())) break;
    x = candidate;
    residual = candidate_residual;
    out.newton_refinements = k + 1;
    if (residual.norm() <= 1e-15 * (qs.norm() + a.norm() * x.norm())) break;
  }
  out.x = x;
  const double scale = qs.norm() + 2 * a.norm() * x.norm() + rs.norm() * x.squaredNorm();
  out.residual = residual.norm() / (scale > 0 ? scale : 1.0);
  out.closed_loop_abscissa = detail::abscissa_of(a + rs * x);
  // Not settled (eigenvalues on the imaginary axis keep the iteration from it), A + R X not
  // Hurwitz, or not a solution: no stabilizing solution.
  if (!converged || !(out.closed_loop_abscissa < 0) || !(out.residual < 1e-8)) {
    out.status = RiccatiStatus::no_stabilizing;
    return out;
  }
  out.status = RiccatiStatus::ok;
  return out;
}

}  // namespace nlhinf
