#pragma once
/// @file
/// The H∞ norm of a stable linear system G(s) = C (sI − A)⁻¹ B + D: sup over ω of σ̄(G(jω)), by the
/// quadratically convergent level-set method of Bruinsma, N. A., Steinbuch, M., "A fast algorithm
/// to compute the H∞-norm of a transfer function matrix", Systems & Control Letters 14(4), 1990.
/// For γ > σ̄(D) the frequencies where γ is a singular value of G(jω) are the imaginary
/// eigenvalues of the Hamiltonian
///
///     H(γ) = [A + B R⁻¹ DᵀC,  B R⁻¹ Bᵀ;  −Cᵀ(I + D R⁻¹ Dᵀ)C,  −(A + B R⁻¹ DᵀC)ᵀ],  R = γ²I − DᵀD;
///
/// so a level γ_lb = max σ̄ over known frequencies is raised to the largest σ̄ at the midpoints of
/// the intervals its level set cuts, until H((1 + 2 tol) γ_lb) has no imaginary eigenvalue: then
/// ‖G‖∞ ∈ [γ_lb, (1 + 2 tol) γ_lb]. What the linear baselines report for every design (the norm of
/// the closed loop's linearization at the trim from d to z).
///
/// Part of nlhinf::design: Eigen only (dynamic sizes: it allocates), never throws.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include "nlhinf/design/channel_crossovers.hpp"

namespace nlhinf {

/// A state-space system ẋ = A x + B w, z = C x + D w, at most analysis::max_loop_states states.
struct StateSpace {
  Eigen::MatrixXd a, b, c, d;
  [[nodiscard]] bool valid() const noexcept {
    const Eigen::Index n = a.rows();
    return n >= 1 && n <= analysis::max_loop_states && a.cols() == n && b.rows() == n && c.cols() == n &&
           d.rows() == c.rows() && d.cols() == b.cols() && b.cols() >= 1 && c.rows() >= 1 && a.allFinite() &&
           b.allFinite() && c.allFinite() && d.allFinite();
  }
};

/// The H∞ norm and where it is reached.
struct HinfNorm {
  double norm = std::numeric_limits<double>::quiet_NaN();        ///< +∞ for an unstable A, NaN for invalid input
  double peak_rad_s = std::numeric_limits<double>::quiet_NaN();  ///< ω of the peak (0: DC, +∞: the D term)
  int iterations = 0;
};

namespace detail {

/// σ̄(G(jω)).
[[nodiscard]] inline double largest_singular_value_at(const StateSpace& g, double w) {
  using C = std::complex<double>;
  Eigen::MatrixXcd m = -g.a.cast<C>();
  m.diagonal().array() += C(0, w);
  const Eigen::MatrixXcd x = Eigen::PartialPivLU<Eigen::MatrixXcd>(m).solve(g.b.cast<C>());
  const Eigen::MatrixXcd response = g.c.cast<C>() * x + g.d.cast<C>();
  if (!response.allFinite()) return std::numeric_limits<double>::infinity();
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(response).singularValues()(0);
}

/// The imaginary eigenvalues (ω ≥ 0, ascending) of H(γ); false when the eigenvalue solver fails.
[[nodiscard]] inline bool level_crossings(const StateSpace& g, double gamma, std::vector<double>& crossings) {
  const Eigen::Index n = g.a.rows(), inputs = g.b.cols(), outputs = g.c.rows();
  const Eigen::MatrixXd r = gamma * gamma * Eigen::MatrixXd::Identity(inputs, inputs) - g.d.transpose() * g.d;
  const Eigen::MatrixXd r_inv = r.inverse();
  const Eigen::MatrixXd e = g.a + g.b * r_inv * g.d.transpose() * g.c;
  Eigen::MatrixXd h(2 * n, 2 * n);
  h << e, g.b * r_inv * g.b.transpose(),
      -g.c.transpose() * (Eigen::MatrixXd::Identity(outputs, outputs) + g.d * r_inv * g.d.transpose()) * g.c,
      -e.transpose();
  HamiltonianEigenvalues values;
  if (!real_matrix_eigenvalues(h, values)) return false;
  crossings.clear();
  const double scale = h.norm();
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    const std::complex<double> l = values(i);
    if (l.imag() >= 0 && std::abs(l.real()) <= 1e-8 * std::max(std::abs(l), 1e-6 * scale))
      crossings.push_back(l.imag());
  }
  std::sort(crossings.begin(), crossings.end());
  return true;
}

}  // namespace detail

/// ‖G‖∞ to `tolerance` relative (see the file comment); +∞ when A is not Hurwitz.
[[nodiscard]] inline HinfNorm hinf_norm(const StateSpace& g, double tolerance = 1e-10) {
  HinfNorm out;
  if (!g.valid()) return out;
  detail::HamiltonianEigenvalues poles;
  if (!detail::real_matrix_eigenvalues(g.a, poles)) return out;
  const double abscissa = poles.real().maxCoeff();
  if (!(abscissa < 0)) {
    out.norm = std::numeric_limits<double>::infinity();
    return out;
  }
  // Start: the larger of σ̄ at DC, at ∞ (the D term) and at the pole nearest the axis (relative
  // damping), as the method recommends.
  double level = detail::largest_singular_value_at(g, 0.0), peak = 0;
  const double at_infinity = g.d.size() ? Eigen::JacobiSVD<Eigen::MatrixXd>(g.d).singularValues()(0) : 0.0;
  if (at_infinity > level) level = at_infinity, peak = std::numeric_limits<double>::infinity();
  double best_ratio = std::numeric_limits<double>::infinity(), resonance = 0;
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    const std::complex<double> p = poles(i);
    if (p.imag() > 0 && std::abs(p.real()) / std::abs(p) < best_ratio)
      best_ratio = std::abs(p.real()) / std::abs(p), resonance = std::abs(p);
  }
  if (resonance > 0) {
    const double v = detail::largest_singular_value_at(g, resonance);
    if (v > level) level = v, peak = resonance;
  }
  if (!(level > 0)) level = std::numeric_limits<double>::min();
  std::vector<double> crossings;
  for (int k = 0; k < 100; ++k) {
    out.iterations = k + 1;
    if (!detail::level_crossings(g, (1 + 2 * tolerance) * level, crossings)) return out;
    if (crossings.empty()) break;  // no frequency reaches (1 + 2 tol) level
    // σ̄ > (1 + 2tol) level between consecutive crossings (and from 0 to the first when the
    // level set starts at DC): the midpoints' largest value is the next level.
    std::vector<double> points;
    if (crossings.size() == 1) points.push_back(crossings[0]);
    for (std::size_t i = 0; i + 1 < crossings.size(); ++i)
      points.push_back(crossings[i] > 0 ? std::sqrt(crossings[i] * crossings[i + 1]) : 0.5 * crossings[i + 1]);
    bool raised = false;
    for (double w : points) {
      const double v = detail::largest_singular_value_at(g, w);
      if (v > level) level = v, peak = w, raised = true;
    }
    if (!raised) break;  // rounding: the level set is numerically empty
  }
  out.norm = level;
  out.peak_rad_s = peak;
  return out;
}

}  // namespace nlhinf
