#pragma once
/// @file
/// The gain crossovers of one channel of a delay-free loop, exactly: the frequencies where
/// |L_i(jω)| = 1 are the imaginary eigenvalues of a Hamiltonian matrix, so no frequency grid is
/// searched and none can be missed between grid points. What the designs under implementation
/// limits evaluate hundreds of times per design (design/implementation_limits.hpp).
///
/// The loop-at-a-time loop of channel i (analysis/margins.hpp's conventions) is the scalar
/// L_i(s) = c (sI − F)⁻¹ b with F = A + B K − b_i k_i (the other five channels closed), b = b_i,
/// c = −k_i. For jω not a pole of L_i, H = [F, b bᵀ; −cᵀc, −Fᵀ] has the eigenvalue jω exactly when
/// |L_i(jω)| = 1: with H [x; p] = jω [x; p] and w = bᵀp, x = (jωI − F)⁻¹ b w, so cx = L_i(jω) w,
/// and p = −(jωI + Fᵀ)⁻¹ cᵀ c x gives w = L_i(−jω) L_i(jω) w = |L_i(jω)|² w, w ≠ 0.
///
/// Numerically: only the states on a path from b to c enter L_i (structural reduction, exact:
/// every walk of F from b's support to c's passes through them only), b and c are scaled to equal
/// norms (L_i unchanged), the eigenvalues with |Re λ| ≤ 1e-6 |λ| are candidates, and each is
/// polished by Newton's method on log|L_i(jω)| and kept only where |L_i| = 1 to 1e-9: a spurious
/// candidate (an uncontrollable pole on the axis) is dropped, a genuine one is exact to rounding.
/// Phase and delay margins then follow margins.hpp's definitions.
///
/// Part of nlhinf::design: noexcept, allocation-free (fixed-maximum-size Eigen types), not
/// real-time (an eigenvalue problem of up to 64 × 64).

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <cmath>
#include <complex>
#include <limits>

#include "nlhinf/analysis/margins.hpp"
#include "nlhinf/core/constants.hpp"

namespace nlhinf {

/// One channel's gain crossovers, as analysis::channel_margins reports them.
struct ChannelCrossovers {
  bool evaluated = false;  ///< false: an invalid or delayed loop, or the eigenvalue solver failed
  int count = 0;           ///< crossovers found (0: |L_i| ≠ 1 at every ω > 0)
  /// ω_c [rad/s] of the crossover that sets the phase margin; NaN without one.
  double crossover_rad_s = std::numeric_limits<double>::quiet_NaN();
  double phase_margin_deg = std::numeric_limits<double>::infinity();        ///< min over crossovers, (−180, 180]
  double delay_margin_s = std::numeric_limits<double>::infinity();          ///< min over crossovers of (0, 2π] / ω_c
  double delay_crossover_rad_s = std::numeric_limits<double>::quiet_NaN();  ///< the crossover setting it
};

namespace detail {

inline constexpr int max_reduced_states = analysis::max_loop_states;
using ReducedMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, max_reduced_states, max_reduced_states>;
using ReducedVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, max_reduced_states, 1>;
using ComplexReducedMatrix =
    Eigen::Matrix<std::complex<double>, Eigen::Dynamic, Eigen::Dynamic, 0, max_reduced_states, max_reduced_states>;
using ComplexReducedVector = Eigen::Matrix<std::complex<double>, Eigen::Dynamic, 1, 0, max_reduced_states, 1>;

/// The scalar loop c (sI − F)⁻¹ b of one channel, reduced to the states between b and c.
struct ScalarLoop {
  ReducedMatrix f;
  ReducedVector b, c;
  [[nodiscard]] int states() const noexcept { return static_cast<int>(f.rows()); }

  /// log|L(jω)| and its derivative in ω; L itself through `value`. False at a pole.
  bool log_modulus(double w, double& value, double& slope, std::complex<double>& l) const noexcept {
    using C = std::complex<double>;
    const int n = states();
    ComplexReducedMatrix m = -f.cast<C>();
    for (int i = 0; i < n; ++i) m(i, i) += C(0, w);
    const Eigen::PartialPivLU<ComplexReducedMatrix> lu(m);
    const ComplexReducedVector x = lu.solve(b.cast<C>());  // (jωI − F)⁻¹ b
    const ComplexReducedVector y = lu.solve(x);            // (jωI − F)⁻² b
    l = c.cast<C>().dot(x);                                // dot conjugates its first argument: c is real
    const C dl = C(0, -1) * c.cast<C>().dot(y);            // dL/dω = j dL/ds = −j c (sI − F)⁻² b
    value = std::log(std::abs(l));
    slope = (dl / l).real();
    return std::isfinite(value) && std::isfinite(slope);
  }
};

/// Channel `channel`'s scalar loop of a delay-free `loop`; its size 0 when L_i ≡ 0.
[[nodiscard]] inline ScalarLoop scalar_loop(const analysis::LinearLoop<double>& loop, int channel) noexcept {
  const int n = loop.states();
  ReducedMatrix f(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      double sum = loop.a(i, j);
      for (int k = 0; k < analysis::loop_channels; ++k)
        if (k != channel) sum += loop.b(i, k) * loop.k(k, j);
      f(i, j) = sum;
    }
  // Reachable from b and reaching c through F's nonzero pattern.
  bool reached[max_reduced_states] = {}, observed[max_reduced_states] = {};
  for (int i = 0; i < n; ++i) {
    reached[i] = loop.b(i, channel) != 0;
    observed[i] = loop.k(channel, i) != 0;
  }
  for (bool grew = true; grew;) {
    grew = false;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        if (f(i, j) == 0) continue;
        if (reached[j] && !reached[i]) reached[i] = grew = true;  // j → i
        if (observed[i] && !observed[j]) observed[j] = grew = true;
      }
  }
  int index[max_reduced_states];
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (reached[i] && observed[i]) index[m++] = i;
  ScalarLoop out;
  out.f.resize(m, m);
  out.b.resize(m);
  out.c.resize(m);
  for (int p = 0; p < m; ++p) {
    for (int q = 0; q < m; ++q) out.f(p, q) = f(index[p], index[q]);
    out.b(p) = loop.b(index[p], channel);
    out.c(p) = -loop.k(channel, index[p]);
  }
  const double nb = out.b.norm(), nc = out.c.norm();
  if (nb > 0 && nc > 0) {  // equal norms: H's off-diagonal blocks balanced, L unchanged
    const double alpha = std::sqrt(nc / nb);
    out.b *= alpha;
    out.c /= alpha;
  }
  return out;
}

using HamiltonianMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 2 * max_reduced_states, 2 * max_reduced_states>;
using HamiltonianEigenvalues = Eigen::Matrix<std::complex<double>, Eigen::Dynamic, 1, 0, 2 * max_reduced_states, 1>;

/// The eigenvalues of a real square matrix of size ≤ 2 max_reduced_states: Eigen's real Francis
/// iteration, and where it does not converge (it stalls on some Hamiltonian matrices, whose
/// eigenvalues come in ±λ, ±λ̄ quadruples) margins.hpp's complex shifted QR. False when neither
/// converges or the matrix is too large.
template <class Derived>
[[nodiscard]] bool real_matrix_eigenvalues(const Eigen::MatrixBase<Derived>& m,
                                           HamiltonianEigenvalues& values) noexcept {
  constexpr int max_h = 2 * max_reduced_states;
  if (m.rows() != m.cols() || m.rows() < 1 || m.rows() > max_h) return false;
  const HamiltonianMatrix h = m;
  const Eigen::EigenSolver<HamiltonianMatrix> solver(h, false);
  if (solver.info() == Eigen::Success) {
    values = solver.eigenvalues();
    return true;
  }
  analysis::detail::ComplexSquare<double, max_h> complex_h = h.cast<std::complex<double>>();
  analysis::detail::ComplexColumn<double, max_h> complex_values;
  if (!analysis::detail::eigenvalues_in_place<double, max_h>(complex_h, complex_values)) return false;
  values = complex_values;
  return true;
}

/// The eigenvalues of H = [F, b bᵀ; −c cᵀ, −Fᵀ] (real_matrix_eigenvalues).
[[nodiscard]] inline bool hamiltonian_eigenvalues(const ScalarLoop& s, HamiltonianEigenvalues& values) noexcept {
  const int m = s.states();
  HamiltonianMatrix h(2 * m, 2 * m);
  h.topLeftCorner(m, m) = s.f;
  h.topRightCorner(m, m) = s.b * s.b.transpose();
  h.bottomLeftCorner(m, m) = -s.c * s.c.transpose();
  h.bottomRightCorner(m, m) = -s.f.transpose();
  return real_matrix_eigenvalues(h, values);
}

}  // namespace detail

/// A delay-free loop prepared for the exact crossovers of its channels and its stability: balanced
/// (analysis::balanced) once for all of them.
class ExactLoop {
 public:
  /// Not valid() for an invalid loop or one with a delay (its loop-at-a-time loops are not
  /// rational: use analysis::channel_margins).
  explicit ExactLoop(const analysis::LinearLoop<double>& loop) noexcept
      : loop_(analysis::balanced(loop)), valid_(loop.valid() && loop.delay == 0) {}

  [[nodiscard]] bool valid() const noexcept { return valid_; }

  /// The gain crossovers of channel `channel` (0 … 5).
  [[nodiscard]] ChannelCrossovers channel(int channel) const noexcept {
    ChannelCrossovers out;
    if (!valid_ || channel < 0 || channel >= analysis::loop_channels) return out;
    const detail::ScalarLoop s = detail::scalar_loop(loop_, channel);
    const int m = s.states();
    out.evaluated = true;
    if (m == 0 || !(s.b.norm() > 0) || !(s.c.norm() > 0)) return out;  // L_i ≡ 0
    detail::HamiltonianEigenvalues eigenvalues;
    if (!detail::hamiltonian_eigenvalues(s, eigenvalues)) {
      out.evaluated = false;
      return out;
    }
    const double pi = Constants<double>::pi();
    for (Eigen::Index e = 0; e < eigenvalues.size(); ++e) {
      const std::complex<double> lambda = eigenvalues(e);
      if (!(lambda.imag() > 0) || !(std::abs(lambda.real()) <= 1e-6 * std::abs(lambda))) continue;
      double w = lambda.imag(), value = 0, slope = 0;
      std::complex<double> l;
      bool ok = s.log_modulus(w, value, slope, l);
      for (int iteration = 0; ok && iteration < 8 && std::abs(value) > 1e-15; ++iteration) {
        if (!(slope != 0)) break;  // a tangency: |L| = 1 to second order already
        double step = value / slope;
        if (std::abs(step) > 0.1 * w) step = step > 0 ? 0.1 * w : -0.1 * w;  // stay near the candidate
        w -= step;
        ok = s.log_modulus(w, value, slope, l);
      }
      if (!ok || !(w > 0) || !(std::abs(value) <= 1e-9)) continue;  // not a crossover
      ++out.count;
      const double pm = analysis::detail::wrap_degrees(180.0 + std::arg(l) * Constants<double>::degrees_per_radian());
      if (pm < out.phase_margin_deg) {
        out.phase_margin_deg = pm;
        out.crossover_rad_s = w;
      }
      const double dm = analysis::detail::wrap_positive_radians(pi + std::arg(l)) / w;
      if (dm < out.delay_margin_s) {
        out.delay_margin_s = dm;
        out.delay_crossover_rad_s = w;
      }
    }
    return out;
  }

  /// max Re λ(A + B K), as analysis::spectral_abscissa (whose solver it falls back on); NaN when
  /// not valid().
  [[nodiscard]] double spectral_abscissa() const noexcept {
    if (!valid_) return std::numeric_limits<double>::quiet_NaN();
    const int n = loop_.states();
    detail::ReducedMatrix closed(n, n);
    closed = loop_.a + loop_.b * loop_.k;
    const Eigen::EigenSolver<detail::ReducedMatrix> solver(closed, false);
    if (solver.info() != Eigen::Success) return analysis::spectral_abscissa(loop_);
    return solver.eigenvalues().real().maxCoeff();
  }

 private:
  analysis::LinearLoop<double> loop_;
  bool valid_ = false;
};

/// ExactLoop(loop).channel(channel): the gain crossovers of one channel of a delay-free loop.
[[nodiscard]] inline ChannelCrossovers channel_crossovers(const analysis::LinearLoop<double>& loop,
                                                          int channel) noexcept {
  return ExactLoop(loop).channel(channel);
}

}  // namespace nlhinf
