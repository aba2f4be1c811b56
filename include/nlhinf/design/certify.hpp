#pragma once
/// @file
/// Certification of a designed set of gains, independent of the optimizer: λmax of the mode's
/// certificate recomputed by the mode class itself, and the left-hand side of the HJPDI
/// (mode.hjpdi(x), Lemma 1 / Eq. 5) evaluated at deterministic pseudo-random states.

#include <cmath>
#include <cstdint>
#include <limits>

#include "nlhinf/control/modes.hpp"
#include "nlhinf/design/problem.hpp"

namespace nlhinf {

namespace detail {
/// SplitMix64 (Steele, Lea & Flood 2014): a tiny generator whose output is fixed by its
/// definition (unlike std::normal_distribution's), so a seed gives the same states on every run.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) noexcept : state_(seed) {}
  [[nodiscard]] std::uint64_t next() noexcept {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [−1, 1): the top 53 bits as a double (exact), then scaled.
  [[nodiscard]] double symmetric_unit() noexcept {
    return static_cast<double>(next() >> 11) * (2.0 / 9007199254740992.0) - 1.0;
  }

 private:
  std::uint64_t state_;
};

/// A vector of uniform [−1, 1) entries times 10^u, u uniform in [−2, 2): states from 10⁻² to 10²
/// in normalized units, so the sample covers small and large deviations.
inline Vector3<double> sample_vector(SplitMix64& rng) noexcept {
  const double scale = std::pow(10.0, 2.0 * rng.symmetric_unit());
  Vector3<double> v;
  for (int i = 0; i < 3; ++i) v(i) = scale * rng.symmetric_unit();
  return v;
}

/// A unit quaternion with a uniformly random axis direction in R⁴ (rejection sampling in the unit ball).
inline Quaternion<double> sample_quaternion(SplitMix64& rng) noexcept {
  for (;;) {
    Quaternion<double> q;
    for (int i = 0; i < 4; ++i) q(i) = rng.symmetric_unit();
    const double n = q.norm();
    if (n > 0.1 && n <= 1.0) return q / n;
  }
}
}  // namespace detail

/// λmax of the mode's certificate at the given gains, from the mode class (M of Eq. 28, A of
/// Eq. 42, ...: Mode::certificate()). NaN when the mode has no certificate or its create() refuses
/// the problem or the gains (e.g. a gain ≤ 0).
[[nodiscard]] inline double certificate_lambda_max(const DesignProblem& problem,
                                                   const ControlGains<double>& g) noexcept {
  return visit_mode(problem.mode, [&](auto tag) {
    using M = typename decltype(tag)::template type<double>;
    if constexpr (ModeProperties<M>::has_certificate) {
      const auto m = M::create(problem.body, problem.trim, problem.weights, g);
      if (m.ok()) return double(m.value().certificate().lambda_max);
    }
    return std::numeric_limits<double>::quiet_NaN();
  });
}

/// What certify() found.
struct Certification {
  double lambda_max = std::numeric_limits<double>::quiet_NaN();  ///< λmax from the mode class
  bool negative_definite = false;  ///< λmax < 0: the HJPDI holds at every state ≠ 0 (Eqs. 28, 42)
  int hjpdi_samples = 0;           ///< states at which the HJPDI left-hand side was evaluated
  /// max over the samples of HJPDI(x)/‖x_c‖², x_c the state the certificate acts on ([σ; ω],
  /// [σ; ε; ω] or σ). The certificate bounds the HJPDI by x_cᵀ M x_c ≤ λmax ‖x_c‖², so this
  /// never exceeds λmax (up to rounding); NaN when nothing was sampled.
  double hjpdi_max_ratio = std::numeric_limits<double>::quiet_NaN();
  bool hjpdi_negative = false;  ///< HJPDI(x) < 0 at every sampled state
};

/// Recomputes λmax with the mode class and evaluates mode.hjpdi(x) at `samples` states drawn by
/// SplitMix64(seed): σ, ω of uniform direction and magnitudes 10⁻²…10² (normalized units) and, for
/// the modes whose law reads the attitude, uniformly random unit quaternions. The same seed gives
/// the same states.
[[nodiscard]] inline Certification certify(const DesignProblem& problem, const ControlGains<double>& g, int samples,
                                           std::uint64_t seed) noexcept {
  Certification c;
  c.lambda_max = certificate_lambda_max(problem, g);
  c.negative_definite = c.lambda_max < 0;
  if (!(c.lambda_max == c.lambda_max) || samples <= 0) return c;  // refused, or nothing to sample
  detail::SplitMix64 rng(seed);
  double worst = -std::numeric_limits<double>::infinity();
  bool negative = true;
  visit_mode(problem.mode, [&](auto tag) {
    using M = typename decltype(tag)::template type<double>;
    if constexpr (ModeProperties<M>::has_certificate) {
      const M m = M::create(problem.body, problem.trim, problem.weights, g).value();
      for (int i = 0; i < samples; ++i) {
        Deviation<double> d;
        d.sigma = detail::sample_vector(rng);
        d.omega = detail::sample_vector(rng);
        if constexpr (ModeProperties<M>::has_attitude) d.attitude = detail::sample_quaternion(rng);
        const typename M::State x = M::state(d);
        const double h = m.hjpdi(x);
        const double ratio = h / M::certificate_coordinates(x).squaredNorm();
        negative = negative && h < 0;
        if (ratio > worst || ratio != ratio) worst = ratio;
      }
    }
  });
  c.hjpdi_samples = samples;
  c.hjpdi_max_ratio = worst;
  c.hjpdi_negative = negative;
  return c;
}

}  // namespace nlhinf
