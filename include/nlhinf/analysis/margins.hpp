#pragma once
/// @file
/// Stability margins of a linear(ized) loop broken at the plant input: classical gain, phase and
/// delay margins loop-at-a-time, and the symmetric disk margin loop-at-a-time and multiloop.
///
/// Conventions.
/// - The loop: ẋ = A x + B v (n ≤ max_loop_states states, v the 6 plant-input channels
///   fx, fy, fz, l, m, n), u = K x (the controller's command), closed by v(t) = u(t − τ) (the same
///   delay τ ≥ 0 in every channel). That interconnection is positive; in the negative-feedback
///   convention of every margin below the loop transfer broken at the plant input is
///   L(s) = −K (sI − A)⁻¹ B e^{−sτ}, and the closed loop is stable when det(I + L(s)) has no zero
///   with Re s ≥ 0 (for τ = 0: A + B K is Hurwitz).
/// - Loop-at-a-time (channel_margins): channel i is broken, the other five stay closed. Its scalar
///   loop is the Schur complement L_i = l_ii − l_ir (I + L_rr)⁻¹ l_ri (r: the other channels), so
///   det(I + L) = det(I + L_rr)(1 + L_i) and a gain g in channel i alone moves the closed-loop
///   poles exactly where 1 + g L_i = 0; 1/(1 + L_i) is the i-th diagonal entry of S = (I + L)⁻¹,
///   which is how it is evaluated (S from the closed-loop resolvent, finite even at open-loop poles
///   on the imaginary axis, where L and the Schur complement's terms are infinite). Computed in the
///   frequency domain, so the delay is exact (no Padé approximant).
/// - Gain crossovers: |L_i(jω)| = 1. Phase margin: 180° + ∠L_i there, wrapped into (−180°, 180°],
///   the smallest over the crossovers (+∞ without one). Delay margin: the smallest over the
///   crossovers of that phase margin in radians, wrapped into (0, 2π], divided by ω_c — the extra
///   delay at which a closed-loop pole first reaches the imaginary axis.
/// - Gain margins: at each phase crossover (L_i(jω) real and negative, including ω = 0 when L_i(0)
///   is finite and negative) the factor g = 1/|L_i| puts a closed-loop pole on the imaginary axis.
///   The upper margin is the smallest such g > 1, the lower the largest g < 1 (an open-loop
///   unstable loop that reducing the gain destabilizes), both in dB = 20 log10 g; +∞ / −∞ when
///   there is none (a strictly proper loop has no crossing at ω → ∞: L → 0 there; |L_i| beyond
///   1/(1000 ε), an integrator's L_i → ∞ at ω → 0 seen through rounding, is no crossing).
/// - Disk margin, symmetric (skew σ = 0): the loop stays stable for every multiplicative factor f
///   in the disk D(α) = {(1 + δ/2)/(1 − δ/2) : |δ| < α}, for the largest such α (Seiler, P.,
///   Packard, A., Gahinet, P., "An Introduction to Disk Margins", IEEE Control Systems Magazine
///   40(5), 2020). Loop-at-a-time α_i = 1 / sup_ω |S_i − 1/2|, S_i = 1/(1 + L_i); multiloop (an
///   independent f_k in every channel) α = 1 / sup_ω μ_Δ(S − I/2), μ for diagonal complex
///   Δ = diag(δ_1 … δ_6). The disk implies the gain margins [(2 − α)/(2 + α), (2 + α)/(2 − α)]
///   (reported as the upper one in dB, +∞ for α ≥ 2) and the phase margin ±2 atan(α/2) (degrees).
///   A strictly proper loop has S → I as ω → ∞, so α ≤ 2 always.
/// - μ is bounded above by min over positive diagonal D of σ̄(D M D⁻¹) (the D-scaling bound:
///   started from the Perron scaling of |M|, then descent on log d with the closed-form gradient
///   ∂ log σ̄ / ∂ log d_i = |u_i|² − |v_i|²), so the reported α is a guaranteed (conservative)
///   margin on the grid; and below by ρ(M U) for a diagonal unitary U (any U gives a lower bound;
///   started from the singular vectors of the optimal scaling, then a pattern search on the
///   phases). With three or fewer coupled channels the D-scaling bound equals μ.
/// - All-channel delay margin: the same extra delay in every channel. det(I + L(jω) e^{−jωτ}) = 0
///   exactly when an eigenvalue λ of L(jω) equals −e^{jωτ}, so τ = min over ω and over the
///   eigenvalues with |λ| = 1 of ((π + arg λ) wrapped into (0, 2π]) / ω. The eigenvalues are
///   followed branch by branch along the grid (nearest match between neighbouring frequencies)
///   and each unit-modulus crossing is refined by bisection.
///
/// Balancing. The top-level functions first balance the loop's state coordinates (balanced():
/// exact power-of-two scaling, L and the poles unchanged), as physical units leave it badly scaled.
///
/// Frequencies. A deterministic logarithmic grid (FrequencyGrid) from 10⁻³ × the smallest to 10² ×
/// the largest modulus of the nonzero eigenvalues of A and A + B K, extended by decades until
/// ‖L(jω)‖_F < 1/2 (so σ̄(L) < 1: no gain or delay crossing above the grid), at most 12 decades,
/// and, with a delay, to 20/τ with steps of at most 0.25/τ rad/s (the delay's phase moves less
/// than 0.25 rad a step); caller-supplied bounds override. Crossings are refined by bisection and
/// the peaks of |S_i − 1/2| and of the μ bound by golden-section search, to `tolerance` relative in
/// ω. Margins are computed whether or not the closed loop is stable: they mean something only for
/// a stable one, which closed_loop_stability() says.
///
/// Real-time core rules: allocation-free (fixed-maximum-size Eigen types, plain loops),
/// noexcept, <Eigen/Core> only (the complex LU and Hessenberg–QR eigenvalue solvers are written
/// out here; σ̄ comes from detail/symmetric.hpp's Jacobi solver). A setup computation: a grid of a
/// few thousand points costs milliseconds loop-at-a-time; the multiloop disk margin, a μ bound at
/// every point, up to about a second for 12 states on one core.

#include <Eigen/Core>

#include <cmath>
#include <complex>
#include <limits>
#include <utility>

#include "nlhinf/core/assert.hpp"
#include "nlhinf/core/constants.hpp"
#include "nlhinf/detail/finite.hpp"
#include "nlhinf/detail/symmetric.hpp"

namespace nlhinf::analysis {

/// The most states a LinearLoop may have (fixed-maximum-size storage: no heap).
inline constexpr int max_loop_states = 32;
/// The plant-input channels fx, fy, fz, l, m, n.
inline constexpr int loop_channels = 6;

template <class Scalar>
using LoopStateMatrix =
    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, max_loop_states, max_loop_states>;
template <class Scalar>
using LoopInputMatrix =
    Eigen::Matrix<Scalar, Eigen::Dynamic, loop_channels, Eigen::ColMajor, max_loop_states, loop_channels>;
template <class Scalar>
using LoopGainMatrix =
    Eigen::Matrix<Scalar, loop_channels, Eigen::Dynamic, Eigen::ColMajor, loop_channels, max_loop_states>;
/// L(jω), 6×6 complex.
template <class Scalar>
using LoopResponse = Eigen::Matrix<std::complex<Scalar>, loop_channels, loop_channels>;

/// ẋ = A x + B v, u = K x, v(t) = u(t − delay): L(s) = −K (sI − A)⁻¹ B e^{−s·delay}.
template <class Scalar>
struct LinearLoop {
  LoopStateMatrix<Scalar> a;  ///< A, n×n
  LoopInputMatrix<Scalar> b;  ///< B, n×6 (columns: the plant-input channels)
  LoopGainMatrix<Scalar> k;   ///< K, 6×n (rows: the controller's command channels)
  Scalar delay = 0;           ///< τ ≥ 0 [s], the same in every channel

  [[nodiscard]] int states() const noexcept { return static_cast<int>(a.rows()); }
  /// Consistent sizes (1 ≤ n ≤ max_loop_states), finite entries, finite delay ≥ 0.
  [[nodiscard]] bool valid() const noexcept {
    const Eigen::Index n = a.rows();
    return n >= 1 && a.cols() == n && b.rows() == n && k.cols() == n && nlhinf::detail::all_finite(a) &&
           nlhinf::detail::all_finite(b) && nlhinf::detail::all_finite(k) && nlhinf::detail::is_finite(delay) &&
           delay >= Scalar(0);
  }
};

/// The margins of one channel (channel_margins) or of all channels at once (all_channel_margins).
template <class Scalar>
struct LoopMargins {
  /// ω_c [rad/s] of the crossover that sets the phase margin; NaN without one (and for `all`).
  Scalar crossover_rad_s = std::numeric_limits<Scalar>::quiet_NaN();
  /// min over crossovers of 180° + ∠L, wrapped into (−180, 180]; +∞ without a crossover (NaN for `all`).
  Scalar phase_margin_deg = std::numeric_limits<Scalar>::quiet_NaN();
  /// The smallest destabilizing gain factor g > 1, in dB; +∞ if none (NaN for `all`).
  Scalar gain_margin_db = std::numeric_limits<Scalar>::quiet_NaN();
  /// The largest destabilizing gain factor g < 1, in dB (negative); −∞ if none (NaN for `all`).
  Scalar gain_margin_low_db = std::numeric_limits<Scalar>::quiet_NaN();
  /// The smallest extra delay [s] that puts a closed-loop pole on the imaginary axis; +∞ if none.
  Scalar delay_margin_s = std::numeric_limits<Scalar>::quiet_NaN();
  /// The frequency [rad/s] of the crossing that sets delay_margin_s; NaN if none.
  Scalar delay_crossover_rad_s = std::numeric_limits<Scalar>::quiet_NaN();
  /// Symmetric disk margin α, guaranteed (from the upper bound of μ for `all`; exact loop-at-a-time).
  Scalar disk_alpha = std::numeric_limits<Scalar>::quiet_NaN();
  /// 1 / (lower bound of μ) at the peak: the true multiloop α lies in [disk_alpha, disk_alpha_upper]
  /// (equal to disk_alpha loop-at-a-time).
  Scalar disk_alpha_upper = std::numeric_limits<Scalar>::quiet_NaN();
  /// The frequency [rad/s] of the peak of |S_i − 1/2| (or of μ); +∞ when the sup is the ω → ∞ limit.
  Scalar disk_peak_rad_s = std::numeric_limits<Scalar>::quiet_NaN();
  Scalar disk_gain_margin_db = std::numeric_limits<Scalar>::quiet_NaN();  ///< 20 log10((2+α)/(2−α)), +∞ for α ≥ 2
  Scalar disk_phase_margin_deg = std::numeric_limits<Scalar>::quiet_NaN();  ///< 2 atan(α/2) in degrees
};

/// The verdict on the closed loop.
template <class Scalar>
struct LoopStability {
  Scalar spectral_abscissa = std::numeric_limits<Scalar>::quiet_NaN();  ///< max Re λ(A + B K), delay-free
  /// The all-channel delay margin of the delay-free loop (+∞ if no crossing).
  Scalar delay_free_delay_margin_s = std::numeric_limits<Scalar>::quiet_NaN();
  /// Delay-free stable (spectral abscissa < 0) and delay < delay_free_delay_margin_s.
  bool stable = false;
};

/// Grid and refinement settings; the defaults derive the range from the loop.
template <class Scalar>
struct MarginOptions {
  Scalar min_frequency_rad_s = 0;    ///< lower end of the grid; ≤ 0: derived from the loop
  Scalar max_frequency_rad_s = 0;    ///< upper end of the grid; ≤ 0: derived from the loop
  int points_per_decade = 300;       ///< logarithmic density
  int max_points = 20000;            ///< cap on the grid size (the delay's linear steps widen to fit)
  Scalar tolerance = Scalar(1e-10);  ///< relative tolerance in ω of every refinement (≥ 8 ε is used)
};

/// μ bounds of a 6×6 complex matrix for diagonal complex perturbations.
template <class Scalar>
struct MuBounds {
  Scalar upper = std::numeric_limits<Scalar>::quiet_NaN();  ///< σ̄(D M D⁻¹) at the best D found
  Scalar lower = std::numeric_limits<Scalar>::quiet_NaN();  ///< ρ(M U) at the best unitary diagonal U found
  Eigen::Matrix<Scalar, loop_channels, 1> log_scaling = Eigen::Matrix<Scalar, loop_channels, 1>::Zero();  ///< log d
};

/// The all-channel delay margin and the frequency of the crossing that sets it.
template <class Scalar>
struct DelayMargin {
  Scalar seconds = std::numeric_limits<Scalar>::infinity();          ///< +∞ if no crossing
  Scalar crossing_rad_s = std::numeric_limits<Scalar>::quiet_NaN();  ///< NaN if no crossing
};

namespace detail {

template <class Scalar>
using Complex = std::complex<Scalar>;
template <class Scalar, int MaxN>
using ComplexSquare = Eigen::Matrix<Complex<Scalar>, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, MaxN, MaxN>;
template <class Scalar, int MaxN>
using ComplexColumn = Eigen::Matrix<Complex<Scalar>, Eigen::Dynamic, 1, Eigen::ColMajor, MaxN, 1>;
template <class Scalar>
using ChannelVector = Eigen::Matrix<Scalar, loop_channels, 1>;
template <class Scalar>
using ComplexChannelVector = Eigen::Matrix<Complex<Scalar>, loop_channels, 1>;

template <class Scalar>
[[nodiscard]] Scalar nan() noexcept {
  return std::numeric_limits<Scalar>::quiet_NaN();
}
template <class Scalar>
[[nodiscard]] Scalar infinity() noexcept {
  return std::numeric_limits<Scalar>::infinity();
}
/// |re| + |im|: a cheap modulus for pivoting and deflation tests.
template <class Scalar>
[[nodiscard]] Scalar abs1(const Complex<Scalar>& z) noexcept {
  return std::abs(z.real()) + std::abs(z.imag());
}
/// x wrapped into (−180, 180].
template <class Scalar>
[[nodiscard]] Scalar wrap_degrees(Scalar x) noexcept {
  return x - Scalar(360) * std::ceil((x - Scalar(180)) / Scalar(360));
}
/// θ wrapped into (0, 2π].
template <class Scalar>
[[nodiscard]] Scalar wrap_positive_radians(Scalar theta) noexcept {
  const Scalar two_pi = Scalar(2) * Constants<Scalar>::pi();
  return theta - two_pi * std::ceil(theta / two_pi) + two_pi;
}
template <class Scalar>
[[nodiscard]] Scalar refinement_tolerance(Scalar requested) noexcept {
  const Scalar floor = Scalar(8) * std::numeric_limits<Scalar>::epsilon();
  return requested > floor ? requested : floor;
}

/// Solves A X = B in place (X overwrites B) by Gaussian elimination with partial pivoting; false
/// when a pivot is zero or below `singular` (then B is garbage).
template <class T, int MaxN, int MaxCols, class Real>
[[nodiscard]] bool solve_in_place(Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, MaxN, MaxN>& a,
                                  Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, MaxN, MaxCols>& b,
                                  Real singular) noexcept {
  const int n = static_cast<int>(a.rows());
  const int m = static_cast<int>(b.cols());
  for (int c = 0; c < n; ++c) {
    int p = c;
    Real best = abs1(a(c, c));
    for (int r = c + 1; r < n; ++r)
      if (abs1(a(r, c)) > best) {
        best = abs1(a(r, c));
        p = r;
      }
    if (!(best > singular)) return false;
    if (p != c) {
      for (int j = c; j < n; ++j) std::swap(a(c, j), a(p, j));
      for (int j = 0; j < m; ++j) std::swap(b(c, j), b(p, j));
    }
    const T inverse = T(1) / a(c, c);
    for (int r = c + 1; r < n; ++r) {
      const T f = a(r, c) * inverse;
      if (f == T(0)) continue;
      for (int j = c + 1; j < n; ++j) a(r, j) -= f * a(c, j);
      for (int j = 0; j < m; ++j) b(r, j) -= f * b(c, j);
    }
  }
  for (int c = n - 1; c >= 0; --c) {
    const T inverse = T(1) / a(c, c);
    for (int j = 0; j < m; ++j) {
      T sum = b(c, j);
      for (int k = c + 1; k < n; ++k) sum -= a(c, k) * b(k, j);
      b(c, j) = sum * inverse;
    }
  }
  return true;
}

/// Eigenvalues of a complex square matrix (destroyed): Householder reduction to Hessenberg form,
/// then the single-shift QR algorithm with Wilkinson shifts and Givens rotations on the active
/// window (eigenvalues only, no Schur vectors). False if it did not converge in 30 n sweeps.
template <class Scalar, int MaxN>
[[nodiscard]] bool eigenvalues_in_place(ComplexSquare<Scalar, MaxN>& h, ComplexColumn<Scalar, MaxN>& values) noexcept {
  using C = Complex<Scalar>;
  const int n = static_cast<int>(h.rows());
  values.resize(n);
  const Scalar eps = std::numeric_limits<Scalar>::epsilon();
  ComplexColumn<Scalar, MaxN> v(n);
  for (int k = 0; k + 2 < n; ++k) {  // Householder: zero h(k+2 …, k)
    Scalar norm2(0);
    for (int i = k + 1; i < n; ++i) norm2 += std::norm(h(i, k));
    if (norm2 == Scalar(0)) continue;
    const Scalar norm = std::sqrt(norm2);
    const C x0 = h(k + 1, k);
    const Scalar x0_abs = std::abs(x0);
    const C phase = x0_abs > Scalar(0) ? x0 / x0_abs : C(1);
    // v = x + phase ‖x‖ e1 (no cancellation); H = I − 2 v vᴴ / ‖v‖².
    for (int i = k + 1; i < n; ++i) v(i) = h(i, k);
    v(k + 1) += phase * norm;
    Scalar v2(0);
    for (int i = k + 1; i < n; ++i) v2 += std::norm(v(i));
    if (v2 == Scalar(0)) continue;
    const Scalar beta = Scalar(2) / v2;
    for (int j = 0; j < n; ++j) {  // rows k+1 … : H ← P H
      C s(0);
      for (int i = k + 1; i < n; ++i) s += std::conj(v(i)) * h(i, j);
      s *= beta;
      for (int i = k + 1; i < n; ++i) h(i, j) -= v(i) * s;
    }
    for (int i = 0; i < n; ++i) {  // columns k+1 … : H ← H P
      C s(0);
      for (int j = k + 1; j < n; ++j) s += h(i, j) * v(j);
      s *= beta;
      for (int j = k + 1; j < n; ++j) h(i, j) -= s * std::conj(v(j));
    }
    for (int i = k + 2; i < n; ++i) h(i, k) = C(0);
  }
  Scalar cs[MaxN] = {};
  C sn[MaxN] = {};
  int hi = n - 1;
  int iterations = 0;
  int total = 0;
  while (hi >= 0) {
    int l = hi;
    for (; l > 0; --l) {
      const Scalar scale = abs1(h(l, l)) + abs1(h(l - 1, l - 1));
      if (abs1(h(l, l - 1)) <= eps * (scale > Scalar(0) ? scale : Scalar(1))) {
        h(l, l - 1) = C(0);
        break;
      }
    }
    if (l == hi) {
      values(hi) = h(hi, hi);
      --hi;
      iterations = 0;
      continue;
    }
    if (++total > 30 * n) return false;
    ++iterations;
    C mu;
    if (iterations % 11 == 10) {  // exceptional shift: breaks a cycle of Wilkinson shifts
      mu = h(hi, hi) + C(Scalar(0.75) * abs1(h(hi, hi - 1)), Scalar(0.5) * abs1(h(hi, hi - 1)));
    } else {  // the eigenvalue of the trailing 2×2 nearer to h(hi, hi)
      const C a = h(hi - 1, hi - 1), b = h(hi - 1, hi), c = h(hi, hi - 1), d = h(hi, hi);
      const C half = (a - d) / Scalar(2);
      const C root = std::sqrt(half * half + b * c);
      const C m1 = d - half + root, m2 = d - half - root;  // (a + d)/2 ± root
      mu = abs1(m1 - d) < abs1(m2 - d) ? m1 : m2;
    }
    for (int k = l; k <= hi; ++k) h(k, k) -= mu;
    for (int k = l; k < hi; ++k) {  // H − μI = Q R: rotations G_k from the left
      const C x = h(k, k), y = h(k + 1, k);
      const Scalar ax = std::abs(x), ay = std::abs(y);
      const Scalar r = std::hypot(ax, ay);
      if (r == Scalar(0)) {
        cs[k] = Scalar(1);
        sn[k] = C(0);
      } else if (ax == Scalar(0)) {
        cs[k] = Scalar(0);
        sn[k] = C(1);
      } else {
        cs[k] = ax / r;
        sn[k] = (x / ax) * std::conj(y) / r;
      }
      for (int j = k; j <= hi; ++j) {
        const C p = h(k, j), q = h(k + 1, j);
        h(k, j) = cs[k] * p + sn[k] * q;
        h(k + 1, j) = -std::conj(sn[k]) * p + cs[k] * q;
      }
    }
    for (int k = l; k < hi; ++k) {  // R Q: the rotations' adjoints from the right
      const int last = k + 2 < hi ? k + 2 : hi;
      for (int i = l; i <= last; ++i) {
        const C p = h(i, k), q = h(i, k + 1);
        h(i, k) = cs[k] * p + std::conj(sn[k]) * q;
        h(i, k + 1) = -sn[k] * p + cs[k] * q;
      }
    }
    for (int k = l; k <= hi; ++k) h(k, k) += mu;
  }
  return true;
}

/// Eigenvalues of a real n×n matrix; false on non-convergence.
template <class Scalar>
[[nodiscard]] bool real_eigenvalues(const LoopStateMatrix<Scalar>& m,
                                    ComplexColumn<Scalar, max_loop_states>& values) noexcept {
  const int n = static_cast<int>(m.rows());
  ComplexSquare<Scalar, max_loop_states> h(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) h(i, j) = Complex<Scalar>(m(i, j), Scalar(0));
  return eigenvalues_in_place<Scalar, max_loop_states>(h, values);
}

/// Eigenvalues of a 6×6 complex matrix (NaN if not converged).
template <class Scalar>
[[nodiscard]] ComplexChannelVector<Scalar> channel_eigenvalues(const LoopResponse<Scalar>& m) noexcept {
  ComplexSquare<Scalar, loop_channels> h = m;
  ComplexColumn<Scalar, loop_channels> values(loop_channels);
  ComplexChannelVector<Scalar> out;
  if (!eigenvalues_in_place<Scalar, loop_channels>(h, values)) {
    out.setConstant(Complex<Scalar>(nan<Scalar>(), nan<Scalar>()));
    return out;
  }
  for (int i = 0; i < loop_channels; ++i) out(i) = values(i);
  return out;
}

/// ρ(M): the largest eigenvalue modulus.
template <class Scalar>
[[nodiscard]] Scalar spectral_radius(const LoopResponse<Scalar>& m) noexcept {
  const ComplexChannelVector<Scalar> values = channel_eigenvalues(m);
  Scalar rho(0);
  for (int i = 0; i < loop_channels; ++i) {
    const Scalar r = std::abs(values(i));
    if (!(r <= rho)) rho = r;  // NaN propagates
  }
  return rho;
}

/// σ̄(X) and unit singular vectors u, v (X v = σ̄ u) from the largest eigenpair of Xᴴ X, solved as
/// the 12×12 real symmetric matrix [Re −Im; Im Re] (each eigenvalue twice) by Jacobi rotations.
template <class Scalar>
[[nodiscard]] Scalar largest_singular_value(const LoopResponse<Scalar>& x, ComplexChannelVector<Scalar>& u,
                                            ComplexChannelVector<Scalar>& v) noexcept {
  using C = Complex<Scalar>;
  constexpr int n = loop_channels;
  Eigen::Matrix<Scalar, 2 * n, 2 * n> real;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      C s(0);
      for (int k = 0; k < n; ++k) s += std::conj(x(k, i)) * x(k, j);
      real(i, j) = real(i + n, j + n) = s.real();
      real(i + n, j) = s.imag();
      real(i, j + n) = -s.imag();
    }
  const auto system = nlhinf::detail::symmetric_eigen_system(real);
  const Scalar lambda = system.values(2 * n - 1);
  if (!(lambda >= Scalar(0))) {
    u.setZero();
    v.setZero();
    return lambda == lambda ? Scalar(0) : nan<Scalar>();
  }
  Scalar norm2(0);
  for (int i = 0; i < n; ++i) {
    v(i) = C(system.vectors(i, 2 * n - 1), system.vectors(i + n, 2 * n - 1));
    norm2 += std::norm(v(i));
  }
  const Scalar norm = std::sqrt(norm2);
  for (int i = 0; i < n; ++i) v(i) /= norm;
  Scalar u2(0);
  for (int i = 0; i < n; ++i) {
    C s(0);
    for (int k = 0; k < n; ++k) s += x(i, k) * v(k);
    u(i) = s;
    u2 += std::norm(s);
  }
  const Scalar sigma = std::sqrt(u2);  // ‖X v‖: more accurate than √λ
  if (sigma > Scalar(0))
    for (int i = 0; i < n; ++i) u(i) /= sigma;
  return sigma;
}

/// D M D⁻¹ with D = diag(e^{s}).
template <class Scalar>
[[nodiscard]] LoopResponse<Scalar> scaled(const LoopResponse<Scalar>& m, const ChannelVector<Scalar>& s) noexcept {
  LoopResponse<Scalar> x;
  for (int i = 0; i < loop_channels; ++i)
    for (int j = 0; j < loop_channels; ++j) x(i, j) = m(i, j) * std::exp(s(i) - s(j));
  return x;
}

/// log d of the Perron scaling of |M| (+ a small positive floor that makes it irreducible):
/// d_i = √(y_i / x_i) with x, y the right and left Perron vectors, so that D |M| D⁻¹ has equal
/// left and right Perron vectors and σ̄(D |M| D⁻¹) = ρ(|M|).
template <class Scalar>
[[nodiscard]] ChannelVector<Scalar> perron_log_scaling(const LoopResponse<Scalar>& m) noexcept {
  constexpr int n = loop_channels;
  Eigen::Matrix<Scalar, n, n> p;
  Scalar largest(0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      p(i, j) = std::abs(m(i, j));
      if (p(i, j) > largest) largest = p(i, j);
    }
  ChannelVector<Scalar> s = ChannelVector<Scalar>::Zero();
  if (!(largest > Scalar(0))) return s;
  const Scalar floor = largest * Scalar(1e-6);
  ChannelVector<Scalar> x = ChannelVector<Scalar>::Ones(), y = ChannelVector<Scalar>::Ones();
  for (int iteration = 0; iteration < 200; ++iteration) {
    ChannelVector<Scalar> xn, yn;
    Scalar sx(0), sy(0);
    for (int i = 0; i < n; ++i) {
      Scalar a(0), b(0);
      for (int j = 0; j < n; ++j) {
        a += (p(i, j) + floor) * x(j);
        b += (p(j, i) + floor) * y(j);
      }
      xn(i) = a;
      yn(i) = b;
      sx += a;
      sy += b;
    }
    Scalar change(0);
    for (int i = 0; i < n; ++i) {
      xn(i) /= sx;
      yn(i) /= sy;
      change += std::abs(xn(i) - x(i)) + std::abs(yn(i) - y(i));
    }
    x = xn;
    y = yn;
    if (change < Scalar(1e-12)) break;
  }
  for (int i = 0; i < n; ++i) s(i) = Scalar(0.5) * std::log(y(i) / x(i));
  return s;
}

/// The D-scaling upper bound of μ from the starting log-scaling s (updated): descent on
/// log σ̄(D M D⁻¹), convex in s = log d, with Armijo backtracking along −∇, ∇_i = |u_i|² − |v_i|².
/// Any s gives a valid bound; `iterations` bounds the work.
template <class Scalar>
[[nodiscard]] Scalar descend_scaling(const LoopResponse<Scalar>& m, ChannelVector<Scalar>& s, int iterations,
                                     ComplexChannelVector<Scalar>& u, ComplexChannelVector<Scalar>& v) noexcept {
  Scalar f = largest_singular_value(scaled(m, s), u, v);
  if (!(f > Scalar(0))) return f;
  Scalar step(1);
  const Scalar small = Scalar(64) * std::numeric_limits<Scalar>::epsilon();
  for (int iteration = 0; iteration < iterations; ++iteration) {
    ChannelVector<Scalar> g;
    Scalar g2(0);
    for (int i = 0; i < loop_channels; ++i) {
      g(i) = std::norm(u(i)) - std::norm(v(i));
      g2 += g(i) * g(i);
    }
    if (g2 < small * small) break;
    bool accepted = false;
    step = step < Scalar(4) ? Scalar(4) * step : Scalar(16);
    ComplexChannelVector<Scalar> un, vn;
    for (int trial = 0; trial < 40; ++trial, step *= Scalar(0.5)) {
      const ChannelVector<Scalar> sn = s - step * g;
      const Scalar fn = largest_singular_value(scaled(m, sn), un, vn);
      if (fn <= f * std::exp(-Scalar(1e-4) * step * g2)) {
        accepted = fn < f;
        if (accepted) {
          s = sn;
          f = fn;
          u = un;
          v = vn;
        }
        break;
      }
    }
    if (!accepted) break;
  }
  return f;
}

/// The lower bound ρ(M U) of μ, U = diag(e^{jθ}): from the phases of the optimal singular vectors
/// (θ_i = arg(v_i / u_i), for which ρ(M U) = σ̄ whenever the D-scaling bound is tight), then a
/// pattern search on each θ_i with halving steps.
template <class Scalar>
[[nodiscard]] Scalar mu_lower_bound(const LoopResponse<Scalar>& m, const ComplexChannelVector<Scalar>& u,
                                    const ComplexChannelVector<Scalar>& v) noexcept {
  ChannelVector<Scalar> theta = ChannelVector<Scalar>::Zero();
  for (int i = 0; i < loop_channels; ++i)
    if (std::abs(u(i)) > Scalar(0) && std::abs(v(i)) > Scalar(0)) theta(i) = std::arg(v(i) / u(i));
  const auto rho = [&m](const ChannelVector<Scalar>& t) noexcept {
    LoopResponse<Scalar> x;
    for (int j = 0; j < loop_channels; ++j) {
      const Complex<Scalar> phase = std::polar(Scalar(1), t(j));
      for (int i = 0; i < loop_channels; ++i) x(i, j) = m(i, j) * phase;
    }
    return spectral_radius(x);
  };
  Scalar best = rho(theta);
  const Scalar plain = spectral_radius(m);  // U = I
  if (plain > best) {
    best = plain;
    theta.setZero();
  }
  for (Scalar step = Constants<Scalar>::pi() / Scalar(2); step > Scalar(1e-7); step *= Scalar(0.5)) {
    bool improved = true;
    for (int sweep = 0; sweep < 8 && improved; ++sweep) {
      improved = false;
      for (int i = 0; i < loop_channels; ++i)
        for (int direction = -1; direction <= 1; direction += 2) {
          ChannelVector<Scalar> t = theta;
          t(i) += Scalar(direction) * step;
          const Scalar r = rho(t);
          if (r > best) {
            best = r;
            theta = t;
            improved = true;
          }
        }
    }
  }
  return best;
}

/// S − I/2.
template <class Scalar>
[[nodiscard]] LoopResponse<Scalar> minus_half(LoopResponse<Scalar> s) noexcept {
  for (int i = 0; i < loop_channels; ++i) s(i, i) -= Scalar(0.5);
  return s;
}

/// Fills the disk fields of `m` from the sup of |S − 1/2| (or of μ).
template <class Scalar>
void set_disk(LoopMargins<Scalar>& m, Scalar sup, Scalar sup_lower) noexcept {
  // sup ≥ 1/2 for a strictly proper loop (S → I as ω → ∞); within rounding of it (|S − 1/2| of a
  // loop k/s is 1/2 at every ω, computed as 1/2 + O(ε)) it is 1/2: α = 2, not 2 − 1e-15, whose
  // implied gain margin would read 313 dB instead of ∞.
  const Scalar half(0.5), snap = half * (Scalar(1) + Scalar(64) * std::numeric_limits<Scalar>::epsilon());
  if (sup > half && sup <= snap) sup = half;
  if (sup_lower > half && sup_lower <= snap) sup_lower = half;
  m.disk_alpha = Scalar(1) / sup;
  m.disk_alpha_upper = Scalar(1) / sup_lower;
  const Scalar a = m.disk_alpha;
  m.disk_gain_margin_db =
      a >= Scalar(2) ? infinity<Scalar>() : Scalar(20) * std::log10((Scalar(2) + a) / (Scalar(2) - a));
  m.disk_phase_margin_deg = Scalar(2) * std::atan(a / Scalar(2)) * Constants<Scalar>::degrees_per_radian();
}

/// Golden-section maximization of f over [lo, hi] in log ω; returns the best (ω, f) seen.
template <class Scalar, class F>
void golden_maximize(F&& f, Scalar lo, Scalar hi, Scalar tolerance, Scalar& best_w, Scalar& best_f) noexcept {
  const Scalar ratio = Scalar(0.38196601125010515);  // (3 − √5)/2
  Scalar a = std::log(lo), b = std::log(hi);
  Scalar x1 = a + ratio * (b - a), x2 = b - ratio * (b - a);
  Scalar f1 = f(std::exp(x1)), f2 = f(std::exp(x2));
  for (int iteration = 0; iteration < 200 && (b - a) > tolerance; ++iteration) {
    if (f1 >= f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = a + ratio * (b - a);
      f1 = f(std::exp(x1));
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = b - ratio * (b - a);
      f2 = f(std::exp(x2));
    }
  }
  if (f1 > best_f) {
    best_f = f1;
    best_w = std::exp(x1);
  }
  if (f2 > best_f) {
    best_f = f2;
    best_w = std::exp(x2);
  }
}

/// Bisection in log ω of a bracket [lo, hi] on which `positive(ω)` changes value.
template <class Scalar, class F>
[[nodiscard]] Scalar bisect(F&& positive, Scalar lo, Scalar hi, bool positive_at_lo, Scalar tolerance) noexcept {
  for (int iteration = 0; iteration < 200 && (hi - lo) > tolerance * hi; ++iteration) {
    const Scalar mid = std::sqrt(lo * hi);
    if (!(mid > lo && mid < hi)) break;
    if (positive(mid) == positive_at_lo)
      lo = mid;
    else
      hi = mid;
  }
  return std::sqrt(lo * hi);
}

/// The few largest local maxima of a sampled function, as brackets [left, right] around each.
template <class Scalar>
struct PeakBrackets {
  static constexpr int size = 4;
  Scalar value[size];
  Scalar left[size];
  Scalar right[size];
  int count = 0;
  PeakBrackets() noexcept {
    for (int i = 0; i < size; ++i) value[i] = left[i] = right[i] = Scalar(0);
  }
  void offer(Scalar v, Scalar l, Scalar r) noexcept {
    int slot = count < size ? count++ : -1;
    if (slot < 0) {  // replace the smallest if v beats it
      slot = 0;
      for (int i = 1; i < size; ++i)
        if (value[i] < value[slot]) slot = i;
      if (!(v > value[slot])) return;
    }
    value[slot] = v;
    left[slot] = l;
    right[slot] = r;
  }
};

/// Streams (ω, f(ω)) and offers every interior local maximum to `peaks`.
template <class Scalar>
struct PeakTracker {
  Scalar w_prev2 = 0, w_prev = 0, f_prev2 = 0, f_prev = 0;
  int seen = 0;
  void add(Scalar w, Scalar f, PeakBrackets<Scalar>& peaks) noexcept {
    if (seen >= 2 && f_prev >= f_prev2 && f_prev >= f && (f_prev > f_prev2 || f_prev > f))
      peaks.offer(f_prev, w_prev2, w);
    w_prev2 = w_prev;
    f_prev2 = f_prev;
    w_prev = w;
    f_prev = f;
    ++seen;
  }
};

}  // namespace detail

namespace detail {
/// −K (jωI − A − c B K)⁻¹ B e (6×6) with e = e^{−jωτ}: c = 0 gives L(jω), c = e gives S(jω) − I
/// (the matrix inversion lemma: (I + L)⁻¹ = I + K (jωI − A − e B K)⁻¹ B e). NaN entries when the
/// matrix is numerically singular (a pole at jω) or the loop is not valid().
template <class Scalar>
[[nodiscard]] LoopResponse<Scalar> resolvent_response(const LinearLoop<Scalar>& loop, Scalar omega,
                                                      bool closed) noexcept {
  using C = std::complex<Scalar>;
  LoopResponse<Scalar> out;
  const int n = loop.states();
  if (!loop.valid() || !nlhinf::detail::is_finite(omega)) {
    out.setConstant(C(nan<Scalar>(), nan<Scalar>()));
    return out;
  }
  const C delay = loop.delay > Scalar(0) ? std::polar(Scalar(1), -omega * loop.delay) : C(1);
  ComplexSquare<Scalar, max_loop_states> m(n, n);
  Eigen::Matrix<C, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, max_loop_states, loop_channels> x(n, loop_channels);
  Scalar norm(0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      C entry(-loop.a(i, j), i == j ? omega : Scalar(0));
      if (closed) {
        Scalar bk(0);
        for (int c = 0; c < loop_channels; ++c) bk += loop.b(i, c) * loop.k(c, j);
        entry -= delay * bk;
      }
      m(i, j) = entry;
      norm += abs1(entry);
    }
  for (int j = 0; j < loop_channels; ++j)
    for (int i = 0; i < n; ++i) x(i, j) = C(loop.b(i, j), Scalar(0));
  // A pivot below n ε ‖M‖ is rounding noise on an exactly singular matrix.
  const Scalar singular = Scalar(n) * std::numeric_limits<Scalar>::epsilon() * (norm > Scalar(0) ? norm : Scalar(1));
  if (!solve_in_place<C, max_loop_states, loop_channels>(m, x, singular)) {
    out.setConstant(C(nan<Scalar>(), nan<Scalar>()));
    return out;
  }
  for (int i = 0; i < loop_channels; ++i)
    for (int j = 0; j < loop_channels; ++j) {
      C sum(0);
      for (int k = 0; k < n; ++k) sum += loop.k(i, k) * x(k, j);
      out(i, j) = -sum * delay;
    }
  return out;
}
}  // namespace detail

/// The same loop in balanced state coordinates x' = D⁻¹ x, D diagonal with powers of two (so the
/// scaling is exact): A' = D⁻¹ A D, B' = D⁻¹ B, K' = K D, with L, S and the closed-loop poles
/// unchanged. D is Parlett & Reinsch's balancing ("Balancing a matrix for calculation of
/// eigenvalues and eigenvectors", Numer. Math. 13, 1969; LAPACK's gebal without permutations) of
/// |A| + |B||K|, so that A and A + B K both have rows and columns of comparable norm. Why: physical
/// units make the loop badly scaled — a hover law's K reaches 6e8 ft·lbf per unit ε, a 0.1 ms
/// actuator puts 1e4 /s into B — and the LU and the QR iteration, whose errors scale with the
/// norm of the matrix, then lose the rigid body's small entries (unbalanced, a 15-state hover loop
/// read as unstable, spectral abscissa +4.6e4 /s, where it is −56 /s). The top-level functions
/// below balance their loop first; balancing a balanced loop leaves it unchanged.
template <class Scalar>
[[nodiscard]] LinearLoop<Scalar> balanced(const LinearLoop<Scalar>& loop) noexcept {
  if (!loop.valid()) return loop;
  using Column = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, max_loop_states, 1>;
  const int n = loop.states();
  LoopStateMatrix<Scalar> m(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      Scalar sum = std::abs(loop.a(i, j));
      for (int c = 0; c < loop_channels; ++c) sum += std::abs(loop.b(i, c)) * std::abs(loop.k(c, j));
      m(i, j) = sum;
    }
  Column d = Column::Ones(n);
  const Scalar radix(2), radix2(4);
  bool changed = true;
  for (int sweep = 0; changed && sweep < 200; ++sweep) {
    changed = false;
    for (int i = 0; i < n; ++i) {
      Scalar c(0), r(0);
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        c += m(j, i);
        r += m(i, j);
      }
      if (!(c > Scalar(0)) || !(r > Scalar(0)) || !nlhinf::detail::is_finite(c + r)) continue;
      Scalar f(1), cs = c;
      for (int k = 0; k < 512 && cs < r / radix2; ++k) {
        cs *= radix2;
        f *= radix;
      }
      for (int k = 0; k < 512 && cs >= r * radix2; ++k) {
        cs /= radix2;
        f /= radix;
      }
      // Scale only when it reduces the row-plus-column norm noticeably (LAPACK's 0.95).
      if (c * f + r / f < Scalar(0.95) * (c + r)) {
        d(i) *= f;
        for (int j = 0; j < n; ++j) {
          m(j, i) *= f;  // column i
          m(i, j) /= f;  // row i
        }
        changed = true;
      }
    }
  }
  LinearLoop<Scalar> out = loop;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) out.a(i, j) = loop.a(i, j) * d(j) / d(i);
    for (int c = 0; c < loop_channels; ++c) out.b(i, c) = loop.b(i, c) / d(i);
    for (int c = 0; c < loop_channels; ++c) out.k(c, i) = loop.k(c, i) * d(i);
  }
  return out;
}

/// L(jω) = −K (jωI − A)⁻¹ B e^{−jωτ} (6×6); NaN entries when jωI − A is numerically singular
/// (an open-loop pole at jω, e.g. an integrator at ω = 0) or the loop is not valid().
template <class Scalar>
[[nodiscard]] LoopResponse<Scalar> frequency_response(const LinearLoop<Scalar>& loop, Scalar omega) noexcept {
  return detail::resolvent_response(loop, omega, false);
}

/// S(jω) = (I + L(jω))⁻¹, computed as I + K (jωI − A − e^{−jωτ} B K)⁻¹ B e^{−jωτ}: finite and
/// well conditioned for a stable closed loop even at open-loop poles on the imaginary axis, where
/// L itself is infinite. NaN entries at a closed-loop pole at jω.
template <class Scalar>
[[nodiscard]] LoopResponse<Scalar> sensitivity(const LinearLoop<Scalar>& loop, Scalar omega) noexcept {
  LoopResponse<Scalar> s = -detail::resolvent_response(loop, omega, true);
  for (int i = 0; i < loop_channels; ++i) s(i, i) += Scalar(1);
  return s;
}

/// The loop-at-a-time scalar loop L_i(jω) of channel i: the Schur complement
/// l_ii − l_ir (I + L_rr)⁻¹ l_ri of L(jω), evaluated as 1/S_ii − 1 (1/(1 + L_i) = S_ii), which
/// stays accurate where L is large or infinite (open-loop poles on the imaginary axis: the
/// Schur complement's terms blow up and cancel there). ∞ where S_ii = 0 (L_i has a pole at jω).
template <class Scalar>
[[nodiscard]] std::complex<Scalar> channel_response(const LinearLoop<Scalar>& loop, int channel,
                                                    Scalar omega) noexcept {
  NLHINF_ASSERT(channel >= 0 && channel < loop_channels);
  const std::complex<Scalar> s = sensitivity(loop, omega)(channel, channel);
  if (s == std::complex<Scalar>(0)) return std::complex<Scalar>(detail::infinity<Scalar>(), Scalar(0));
  return Scalar(1) / s - Scalar(1);
}

/// max Re λ(A + B K): the delay-free closed loop is stable when it is negative; NaN when the loop
/// is not valid() or the QR iteration did not converge.
template <class Scalar>
[[nodiscard]] Scalar spectral_abscissa(const LinearLoop<Scalar>& input) noexcept {
  const LinearLoop<Scalar> loop = balanced(input);
  if (!loop.valid()) return detail::nan<Scalar>();
  const int n = loop.states();
  LoopStateMatrix<Scalar> closed(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      Scalar sum = loop.a(i, j);
      for (int c = 0; c < loop_channels; ++c) sum += loop.b(i, c) * loop.k(c, j);
      closed(i, j) = sum;
    }
  detail::ComplexColumn<Scalar, max_loop_states> values;
  if (!detail::real_eigenvalues(closed, values)) return detail::nan<Scalar>();
  Scalar abscissa = -detail::infinity<Scalar>();
  for (int i = 0; i < n; ++i)
    if (values(i).real() > abscissa) abscissa = values(i).real();
  return abscissa;
}

/// The deterministic logarithmic grid: ω_0 = lo, ω_{k+1} = min(ω_k r, ω_k + max_step), up to hi.
template <class Scalar>
struct FrequencyGrid {
  Scalar lo = 0;                                              ///< first frequency [rad/s]
  Scalar hi = 0;                                              ///< last frequency [rad/s]
  Scalar ratio = 1;                                           ///< r = 10^(1/points_per_decade)
  Scalar max_step = std::numeric_limits<Scalar>::infinity();  ///< [rad/s], finite with a delay
  [[nodiscard]] Scalar next(Scalar w) const noexcept {
    const Scalar geometric = w * ratio, linear = w + max_step;
    const Scalar step = geometric < linear ? geometric : linear;
    return step < hi ? step : hi;
  }
};

/// The grid for `loop` (see the file comment); options' bounds override the derived ones.
template <class Scalar>
[[nodiscard]] FrequencyGrid<Scalar> frequency_grid(const LinearLoop<Scalar>& input,
                                                   const MarginOptions<Scalar>& options = {}) noexcept {
  const LinearLoop<Scalar> loop = balanced(input);
  FrequencyGrid<Scalar> grid;
  const int n = loop.states();
  Scalar smallest = detail::infinity<Scalar>(), largest(0);
  Scalar norm_a(0), norm_b(0), norm_k(0);
  if (loop.valid()) {
    LoopStateMatrix<Scalar> closed(n, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        Scalar sum = loop.a(i, j);
        for (int c = 0; c < loop_channels; ++c) sum += loop.b(i, c) * loop.k(c, j);
        closed(i, j) = sum;
      }
    norm_a = loop.a.norm();  // Frobenius norms bound the 2-norms
    norm_b = loop.b.norm();
    norm_k = loop.k.norm();
    const Scalar scale = norm_a + closed.norm();
    for (int pass = 0; pass < 2; ++pass) {
      detail::ComplexColumn<Scalar, max_loop_states> values;
      if (!detail::real_eigenvalues(pass == 0 ? loop.a : closed, values)) continue;
      for (int i = 0; i < n; ++i) {
        const Scalar r = std::abs(values(i));
        if (r > Scalar(1e3) * std::numeric_limits<Scalar>::epsilon() * scale) {  // not a rounded zero
          if (r < smallest) smallest = r;
          if (r > largest) largest = r;
        }
      }
    }
  }
  // Above 2 (‖A‖ + ‖K‖‖B‖), ‖(jωI − A)⁻¹‖ ≤ 1/(ω − ‖A‖) gives σ̄(L) < 1; in physical units that
  // bound is loose by decades (‖K‖‖B‖ ≫ the loop's bandwidth), so it only sets the scale of a
  // loop of integrators. The grid ends where ‖L(jω)‖_F (≥ σ̄(L)) has fallen below 1/2 instead.
  const Scalar gain_bound = Scalar(2) * (norm_a + norm_k * norm_b);
  if (!(largest > Scalar(0))) {  // only integrators (or nothing): the loop gain sets the scale
    largest = gain_bound > Scalar(0) ? gain_bound : Scalar(1);
    smallest = largest;
  }
  Scalar lo = Scalar(1e-3) * smallest;
  Scalar hi = Scalar(1e2) * largest;
  if (loop.valid()) {
    LinearLoop<Scalar> delay_free = loop;
    delay_free.delay = Scalar(0);
    for (int k = 0; k < 16; ++k) {
      const Scalar l = frequency_response(delay_free, hi).norm();
      if (l < Scalar(0.5)) break;  // (NaN, a pole exactly at hi: step on)
      hi *= Scalar(10);
    }
  }
  if (loop.delay > Scalar(0)) {
    const Scalar delay_top = Scalar(20) / loop.delay;
    if (delay_top > hi) hi = delay_top;
    grid.max_step = Scalar(0.25) / loop.delay;
  }
  if (hi > Scalar(1e12) * lo) lo = hi * Scalar(1e-12);  // at most 12 decades
  if (options.min_frequency_rad_s > Scalar(0)) lo = options.min_frequency_rad_s;
  if (options.max_frequency_rad_s > Scalar(0)) hi = options.max_frequency_rad_s;
  if (!(hi > lo)) hi = lo * Scalar(10);
  const int per_decade = options.points_per_decade > 1 ? options.points_per_decade : 2;
  grid.lo = lo;
  grid.hi = hi;
  grid.ratio = std::pow(Scalar(10), Scalar(1) / Scalar(per_decade));
  const Scalar geometric_points = std::log10(hi / lo) * Scalar(per_decade);
  const Scalar budget = Scalar(options.max_points) - geometric_points;
  if (grid.max_step < detail::infinity<Scalar>() && hi / grid.max_step > budget)
    grid.max_step = hi / (budget > Scalar(100) ? budget : Scalar(100));  // capped: coarser delay steps
  return grid;
}

/// The all-channel delay margin (the same extra delay in every channel; see the file comment).
template <class Scalar>
[[nodiscard]] DelayMargin<Scalar> all_channel_delay_margin(const LinearLoop<Scalar>& input,
                                                           const MarginOptions<Scalar>& options = {}) noexcept {
  const LinearLoop<Scalar> loop = balanced(input);
  using C = std::complex<Scalar>;
  using Values = detail::ComplexChannelVector<Scalar>;
  DelayMargin<Scalar> out;
  if (!loop.valid()) {
    out.seconds = detail::nan<Scalar>();
    return out;
  }
  const FrequencyGrid<Scalar> grid = frequency_grid(loop, options);
  const Scalar tolerance = detail::refinement_tolerance(options.tolerance);
  const auto eigenvalues_at = [&loop](Scalar w) noexcept {
    return detail::channel_eigenvalues(frequency_response(loop, w));
  };
  // The eigenvalue of `values` nearest to `target`.
  const auto nearest = [](const Values& values, const C& target) noexcept {
    int best = 0;
    for (int i = 1; i < loop_channels; ++i)
      if (std::abs(values(i) - target) < std::abs(values(best) - target)) best = i;
    return values(best);
  };
  Values previous = eigenvalues_at(grid.lo);
  Scalar w_previous = grid.lo;
  for (Scalar w = grid.next(grid.lo); w_previous < grid.hi; w_previous = w, w = grid.next(w)) {
    const Values raw = eigenvalues_at(w);
    // Greedy matching: the closest remaining (previous, current) pair first.
    Values current = raw;
    bool used_previous[loop_channels] = {}, used_current[loop_channels] = {};
    for (int pair = 0; pair < loop_channels; ++pair) {
      int bp = -1, bc = -1;
      Scalar bd = detail::infinity<Scalar>();
      for (int p = 0; p < loop_channels; ++p) {
        if (used_previous[p]) continue;
        for (int c = 0; c < loop_channels; ++c) {
          if (used_current[c]) continue;
          const Scalar d = std::abs(previous(p) - raw(c));
          if (bp < 0 || d < bd) {
            bd = d;
            bp = p;
            bc = c;
          }
        }
      }
      used_previous[bp] = used_current[bc] = true;
      current(bp) = raw(bc);
    }
    for (int branch = 0; branch < loop_channels; ++branch) {
      const bool outside_before = std::abs(previous(branch)) > Scalar(1);
      const bool outside_now = std::abs(current(branch)) > Scalar(1);
      if (outside_before == outside_now) continue;
      Scalar lo = w_previous, hi = w;
      C lambda_lo = previous(branch), lambda_hi = current(branch);
      for (int iteration = 0; iteration < 200 && (hi - lo) > tolerance * hi; ++iteration) {
        const Scalar mid = std::sqrt(lo * hi);
        if (!(mid > lo && mid < hi)) break;
        const C lambda = nearest(eigenvalues_at(mid), (lambda_lo + lambda_hi) / Scalar(2));
        if ((std::abs(lambda) > Scalar(1)) == outside_before) {
          lo = mid;
          lambda_lo = lambda;
        } else {
          hi = mid;
          lambda_hi = lambda;
        }
      }
      const Scalar wc = std::sqrt(lo * hi);
      const C lambda = nearest(eigenvalues_at(wc), (lambda_lo + lambda_hi) / Scalar(2));
      const Scalar tau = detail::wrap_positive_radians(Constants<Scalar>::pi() + std::arg(lambda)) / wc;
      if (tau < out.seconds) {
        out.seconds = tau;
        out.crossing_rad_s = wc;
      }
    }
    previous = current;
  }
  return out;
}

/// Delay-free stability (the eigenvalues of A + B K) and, with a delay, whether it is below the
/// all-channel delay margin of the delay-free loop (the first delay at which a pole reaches the
/// imaginary axis: stable for every smaller delay).
template <class Scalar>
[[nodiscard]] LoopStability<Scalar> closed_loop_stability(const LinearLoop<Scalar>& input,
                                                          const MarginOptions<Scalar>& options = {}) noexcept {
  const LinearLoop<Scalar> loop = balanced(input);
  LoopStability<Scalar> out;
  out.spectral_abscissa = spectral_abscissa(loop);
  if (!(out.spectral_abscissa == out.spectral_abscissa)) return out;
  LinearLoop<Scalar> delay_free = loop;
  delay_free.delay = Scalar(0);
  out.delay_free_delay_margin_s = all_channel_delay_margin(delay_free, options).seconds;
  out.stable = out.spectral_abscissa < Scalar(0) && loop.delay < out.delay_free_delay_margin_s;
  return out;
}

/// closed_loop_stability(loop, options).stable.
template <class Scalar>
[[nodiscard]] bool closed_loop_stable(const LinearLoop<Scalar>& loop,
                                      const MarginOptions<Scalar>& options = {}) noexcept {
  return closed_loop_stability(loop, options).stable;
}

/// μ bounds of m for diagonal complex Δ (see the file comment); `log_scaling` warm-starts the
/// D-scaling descent (the Perron scaling is tried too and the better start taken).
template <class Scalar>
[[nodiscard]] MuBounds<Scalar> mu_bounds(const LoopResponse<Scalar>& m, bool with_lower = true, int iterations = 100,
                                         const detail::ChannelVector<Scalar>* log_scaling = nullptr) noexcept {
  MuBounds<Scalar> out;
  if (!nlhinf::detail::all_finite(m)) return out;
  detail::ComplexChannelVector<Scalar> u, v;
  detail::ChannelVector<Scalar> s = detail::perron_log_scaling(m);
  if (log_scaling != nullptr) {
    const Scalar perron = detail::largest_singular_value(detail::scaled(m, s), u, v);
    const Scalar warm = detail::largest_singular_value(detail::scaled(m, *log_scaling), u, v);
    if (warm < perron) s = *log_scaling;
  }
  out.upper = detail::descend_scaling(m, s, iterations, u, v);
  s.array() -= s.mean();  // D is defined up to a factor
  out.log_scaling = s;
  if (with_lower) {
    out.lower = detail::mu_lower_bound(m, u, v);
    if (out.lower > out.upper) out.lower = out.upper;  // rounding: μ̲ ≤ μ ≤ μ̄
  }
  return out;
}

/// Loop-at-a-time margins of channel i (0 … 5) — see the file comment for every definition.
template <class Scalar>
[[nodiscard]] LoopMargins<Scalar> channel_margins(const LinearLoop<Scalar>& input, int channel,
                                                  const MarginOptions<Scalar>& options = {}) noexcept {
  const LinearLoop<Scalar> loop = balanced(input);
  using C = std::complex<Scalar>;
  LoopMargins<Scalar> out;
  NLHINF_ASSERT(channel >= 0 && channel < loop_channels);
  if (!loop.valid() || channel < 0 || channel >= loop_channels) return out;
  const FrequencyGrid<Scalar> grid = frequency_grid(loop, options);
  const Scalar tolerance = detail::refinement_tolerance(options.tolerance);
  const auto at = [&loop, channel](Scalar w) noexcept { return channel_response(loop, channel, w); };
  // |S_i − 1/2| straight from S (accurate where L_i is large).
  const auto disk_at = [&loop, channel](Scalar w) noexcept {
    return std::abs(sensitivity(loop, w)(channel, channel) - Scalar(0.5));
  };
  const auto disk = [](const C& l) noexcept { return std::abs(C(1) - l) / (Scalar(2) * std::abs(C(1) + l)); };
  const Scalar inf = detail::infinity<Scalar>();
  Scalar phase_margin = inf, crossover = detail::nan<Scalar>();
  Scalar delay_margin = inf, delay_crossover = detail::nan<Scalar>();
  Scalar gain_up = inf, gain_low(0);
  // The disk's sup: at least the ω → ∞ limit |S − 1/2| → 1/2 of a strictly proper loop.
  Scalar disk_sup = Scalar(0.5), disk_w = inf;
  const auto phase_crossing = [&](const C& l) noexcept {
    const Scalar g = Scalar(1) / std::abs(l);
    // |L_i| beyond 1/(1000 ε) is S_ii rounded away from 0 (an integrator's infinite L_i at ω → 0).
    if (!(g > Scalar(1e3) * std::numeric_limits<Scalar>::epsilon())) return;
    if (g > Scalar(1) && g < gain_up) gain_up = g;
    if (g < Scalar(1) && g > gain_low) gain_low = g;
  };
  const C dc = at(Scalar(0));  // real for a real loop; NaN with an integrator
  if (nlhinf::detail::is_finite(dc.real()) && nlhinf::detail::is_finite(dc.imag())) {
    if (dc.real() < Scalar(0)) phase_crossing(dc);
    if (disk(dc) > disk_sup) {
      disk_sup = disk(dc);
      disk_w = Scalar(0);
    }
  }
  detail::PeakBrackets<Scalar> peaks;
  detail::PeakTracker<Scalar> tracker;
  C previous = at(grid.lo);
  Scalar w_previous = grid.lo;
  tracker.add(grid.lo, disk(previous), peaks);
  for (Scalar w = grid.next(grid.lo); w_previous < grid.hi; w_previous = w, w = grid.next(w)) {
    const C l = at(w);
    const Scalar d = disk(l);
    tracker.add(w, d, peaks);
    if (d > disk_sup) {
      disk_sup = d;
      disk_w = w;
    }
    const bool above = std::abs(previous) > Scalar(1);
    if ((std::abs(l) > Scalar(1)) != above) {  // gain crossover
      const Scalar wc = detail::bisect([&at](Scalar x) noexcept { return std::abs(at(x)) > Scalar(1); }, w_previous, w,
                                       above, tolerance);
      const C lc = at(wc);
      const Scalar pm = detail::wrap_degrees(Scalar(180) + std::arg(lc) * Constants<Scalar>::degrees_per_radian());
      if (pm < phase_margin) {
        phase_margin = pm;
        crossover = wc;
      }
      const Scalar dm = detail::wrap_positive_radians(Constants<Scalar>::pi() + std::arg(lc)) / wc;
      if (dm < delay_margin) {
        delay_margin = dm;
        delay_crossover = wc;
      }
    }
    const bool upper = previous.imag() > Scalar(0);
    if ((l.imag() > Scalar(0)) != upper && (previous.real() < Scalar(0) || l.real() < Scalar(0))) {  // phase crossover?
      const Scalar wp = detail::bisect([&at](Scalar x) noexcept { return at(x).imag() > Scalar(0); }, w_previous, w,
                                       upper, tolerance);
      const C lp = at(wp);
      // A sign change through a pole on the imaginary axis is no crossing: Im must vanish.
      if (lp.real() < Scalar(0) && std::abs(lp.imag()) <= Scalar(1e-6) * std::abs(lp)) phase_crossing(lp);
    }
    previous = l;
  }
  for (int p = 0; p < peaks.count; ++p)
    detail::golden_maximize(disk_at, peaks.left[p], peaks.right[p], tolerance, disk_w, disk_sup);
  out.crossover_rad_s = crossover;
  out.phase_margin_deg = phase_margin;
  out.gain_margin_db = gain_up < inf ? Scalar(20) * std::log10(gain_up) : inf;
  out.gain_margin_low_db = gain_low > Scalar(0) ? Scalar(20) * std::log10(gain_low) : -inf;
  out.delay_margin_s = delay_margin;
  out.delay_crossover_rad_s = delay_crossover;
  out.disk_peak_rad_s = disk_w;
  detail::set_disk(out, disk_sup, disk_sup);
  return out;
}

/// Multiloop margins: the symmetric disk margin for independent factors in all six channels (μ
/// bounds) and the all-channel delay margin; the crossover and gain fields are NaN.
template <class Scalar>
[[nodiscard]] LoopMargins<Scalar> all_channel_margins(const LinearLoop<Scalar>& input,
                                                      const MarginOptions<Scalar>& options = {}) noexcept {
  const LinearLoop<Scalar> loop = balanced(input);
  LoopMargins<Scalar> out;
  if (!loop.valid()) return out;
  const DelayMargin<Scalar> delay = all_channel_delay_margin(loop, options);
  out.delay_margin_s = delay.seconds;
  out.delay_crossover_rad_s = delay.crossing_rad_s;
  const FrequencyGrid<Scalar> grid = frequency_grid(loop, options);
  const Scalar tolerance = detail::refinement_tolerance(options.tolerance);
  detail::ChannelVector<Scalar> warm = detail::ChannelVector<Scalar>::Zero();
  // On the grid: a few descent steps from the previous frequency's scaling (each a valid bound);
  // at the peaks: the full descent.
  const auto mu_at = [&loop, &warm](Scalar w, int iterations) noexcept {
    const MuBounds<Scalar> b = mu_bounds(detail::minus_half(sensitivity(loop, w)), false, iterations, &warm);
    if (b.upper == b.upper) warm = b.log_scaling;
    return b.upper;
  };
  Scalar sup = Scalar(0.5), sup_w = detail::infinity<Scalar>();  // S − I/2 → −I/2 as ω → ∞
  const LoopResponse<Scalar> dc = sensitivity(loop, Scalar(0));
  if (nlhinf::detail::all_finite(dc)) {
    const Scalar value = mu_bounds(detail::minus_half(dc), false).upper;
    if (value > sup) {
      sup = value;
      sup_w = Scalar(0);
    }
  }
  detail::PeakBrackets<Scalar> peaks;
  detail::PeakTracker<Scalar> tracker;
  for (Scalar w = grid.lo;; w = grid.next(w)) {
    const Scalar value = mu_at(w, 8);
    tracker.add(w, value, peaks);
    if (value > sup) {
      sup = value;
      sup_w = w;
    }
    if (!(w < grid.hi)) break;
  }
  for (int p = 0; p < peaks.count; ++p)
    detail::golden_maximize([&mu_at](Scalar x) noexcept { return mu_at(x, 100); }, peaks.left[p], peaks.right[p],
                            tolerance, sup_w, sup);
  Scalar lower = Scalar(0.5);  // the ω → ∞ limit is exact (M → −I/2)
  if (sup_w < detail::infinity<Scalar>()) {
    const MuBounds<Scalar> at_peak = mu_bounds(detail::minus_half(sensitivity(loop, sup_w)), true, 200, &warm);
    if (at_peak.lower > lower) lower = at_peak.lower;
    if (at_peak.upper == at_peak.upper && at_peak.upper > sup) sup = at_peak.upper;
  }
  out.disk_peak_rad_s = sup_w;
  detail::set_disk(out, sup, lower);
  return out;
}

}  // namespace nlhinf::analysis
