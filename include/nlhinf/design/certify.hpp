#pragma once
/// @file
/// Certification of a designed set of gains, independent of the optimizer: λmax of the mode's
/// certificate recomputed by the mode class itself, and the left-hand side of the HJPDI
/// (mode.hjpdi(x), Lemma 1 / Eq. 5) evaluated at deterministic pseudo-random states.

#include <cmath>
#include <cstdint>
#include <limits>

#include "nlhinf/control/hover.hpp"
#include "nlhinf/control/velocity_attitude.hpp"
#include "nlhinf/control/velocity_body_rate.hpp"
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
/// Eq. 42, Eq. 42 with Σ0 = 0, or A11 for the hover velocity loop). NaN when the mode class
/// refuses the problem or the gains (e.g. a gain ≤ 0).
[[nodiscard]] inline double certificate_lambda_max(const DesignProblem& problem,
                                                   const ControlGains<double>& g) noexcept {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  switch (problem.mode) {
    case DesignMode::velocity_body_rate: {
      const auto m = VelocityBodyRateModed::create(problem.body, problem.trim, problem.weights, g);
      return m.ok() ? m.value.certificate().lambda_max : nan;
    }
    case DesignMode::velocity_attitude: {
      const auto m = VelocityAttitudeModed::create(problem.body, problem.trim, problem.weights, g);
      return m.ok() ? m.value.certificate().lambda_max : nan;
    }
    case DesignMode::hover: {
      const auto m = HoverModed::create(problem.body, problem.weights, g);
      return m.ok() ? m.value.certificate().lambda_max : nan;
    }
    case DesignMode::hover_velocity_only: {
      const auto m = HoverVelocityLoopd::create(problem.body, problem.weights, g);
      return m.ok() ? m.value.certificate().lambda_max : nan;
    }
  }
  return nan;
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
/// the attitude modes, uniformly random unit quaternions. The same seed gives the same states.
[[nodiscard]] inline Certification certify(const DesignProblem& problem, const ControlGains<double>& g, int samples,
                                           std::uint64_t seed) noexcept {
  Certification c;
  c.lambda_max = certificate_lambda_max(problem, g);
  c.negative_definite = c.lambda_max < 0;
  if (!(c.lambda_max == c.lambda_max) || samples <= 0) return c;  // refused, or nothing to sample
  detail::SplitMix64 rng(seed);
  double worst = -std::numeric_limits<double>::infinity();
  bool negative = true;
  const auto record = [&](double h, double norm2) {
    negative = negative && h < 0;
    const double ratio = h / norm2;
    if (ratio > worst || ratio != ratio) worst = ratio;
  };
  switch (problem.mode) {
    case DesignMode::velocity_body_rate: {
      const auto m = VelocityBodyRateModed::create(problem.body, problem.trim, problem.weights, g).value;
      for (int i = 0; i < samples; ++i) {
        Vector6<double> x;
        x.head<3>() = detail::sample_vector(rng);
        x.tail<3>() = detail::sample_vector(rng);
        record(m.hjpdi(x), x.squaredNorm());
      }
      break;
    }
    case DesignMode::velocity_attitude: {
      const auto m = VelocityAttitudeModed::create(problem.body, problem.trim, problem.weights, g).value;
      for (int i = 0; i < samples; ++i) {
        const Vector3<double> sigma = detail::sample_vector(rng), omega = detail::sample_vector(rng);
        const Quaternion<double> q = detail::sample_quaternion(rng);
        record(m.hjpdi(make_attitude_state(sigma, q, omega)),
               sigma.squaredNorm() + q.tail<3>().squaredNorm() + omega.squaredNorm());
      }
      break;
    }
    case DesignMode::hover: {
      const auto m = HoverModed::create(problem.body, problem.weights, g).value;
      for (int i = 0; i < samples; ++i) {
        const Vector3<double> sigma = detail::sample_vector(rng), omega = detail::sample_vector(rng);
        const Quaternion<double> q = detail::sample_quaternion(rng);
        record(m.hjpdi(make_attitude_state(sigma, q, omega)),
               sigma.squaredNorm() + q.tail<3>().squaredNorm() + omega.squaredNorm());
      }
      break;
    }
    case DesignMode::hover_velocity_only: {
      const auto m = HoverVelocityLoopd::create(problem.body, problem.weights, g).value;
      for (int i = 0; i < samples; ++i) {
        const Vector3<double> sigma = detail::sample_vector(rng), omega = detail::sample_vector(rng);
        record(m.hjpdi(sigma, omega), sigma.squaredNorm());
      }
      break;
    }
  }
  c.hjpdi_samples = samples;
  c.hjpdi_max_ratio = worst;
  c.hjpdi_negative = negative;
  return c;
}

}  // namespace nlhinf
