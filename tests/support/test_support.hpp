#pragma once
// Shared fixtures of the regression suite: the paper's two vehicles, a portable random source
// and central finite differences.

#include <cmath>
#include <cstdint>
#include <limits>

#include "nlhinf/core/attitude.hpp"
#include "nlhinf/core/mass_properties.hpp"
#include "nlhinf/core/normalization.hpp"
#include "nlhinf/core/rigid_body.hpp"
#include "nlhinf/core/weights.hpp"

namespace nlhinf::test {

/// F-16 of Sec. VII.C: m_s = 636.6 slug, Ixx 9496, Iyy 55 814, Izz 63 100, Ixz −982 slug·ft².
template <class Scalar = double>
MassProperties<Scalar> f16() {
  return MassProperties<Scalar>::create(
             Scalar(636.6),
             InertiaComponents<Scalar>{Scalar(9496), Scalar(55814), Scalar(63100), Scalar(0), Scalar(-982), Scalar(0)})
      .value();
}

/// DRA Research Lynx ZD559 of Sec. VII (Fig. 7): 295.6 slug, Ixx 2041.1, Iyy 10 256.42,
/// Izz 9005.61, Ixz −1500.9 slug·ft².
template <class Scalar = double>
MassProperties<Scalar> lynx() {
  return MassProperties<Scalar>::create(
             Scalar(295.6), InertiaComponents<Scalar>{Scalar(2041.1), Scalar(10256.42), Scalar(9005.61), Scalar(0),
                                                      Scalar(-1500.9), Scalar(0)})
      .value();
}

/// The paper's F-16 trim: Σ0 = [500, 20, 2] ft/s, Ω0 = [0.1, 0.1, 0.1] rad/s.
template <class Scalar = double>
Trim<Scalar> f16_trim() {
  return Trim<Scalar>{Vector3<Scalar>(Scalar(500), Scalar(20), Scalar(2)),
                      Vector3<Scalar>(Scalar(0.1), Scalar(0.1), Scalar(0.1))};
}

/// γ = 2 and every ρ = 1 (Sec. VII.C).
template <class Scalar = double>
DesignWeights<Scalar> paper_weights() {
  return DesignWeights<Scalar>{Scalar(2), Scalar(1), Scalar(1), Scalar(1), Scalar(1)};
}

/// A vehicle, trim and weights in one unit system (physical or normalized).
template <class Scalar>
struct Problem {
  MassProperties<Scalar> body;
  Trim<Scalar> trim;
  DesignWeights<Scalar> weights;
};

/// The same problem in normalized units (Sec. VII.B) with reference speed `speed`.
template <class Scalar>
Problem<Scalar> normalized(const Problem<Scalar>& p, Scalar speed) {
  const auto n = Normalization<Scalar>::create(p.body, speed).value();
  return Problem<Scalar>{n.normalize(p.body), n.normalize(p.trim), p.weights};
}

/// SplitMix64: the same stream on every compiler and standard library (std distributions are not).
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t bits() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double uniform() { return double(bits() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box–Muller).
  double normal() {
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  /// A vector with entries uniform in [−scale, scale].
  template <class Scalar, int N>
  Vector<Scalar, N> vector(double scale) {
    Vector<Scalar, N> v;
    for (int i = 0; i < N; ++i) v(i) = Scalar(uniform(-scale, scale));
    return v;
  }
  template <class Scalar>
  Vector3<Scalar> vector3(double scale) {
    return vector<Scalar, 3>(scale);
  }
  /// A magnitude log-uniform over [10^lo, 10^hi]: exercises both small and large deviations.
  double log_uniform(double lo, double hi) { return std::pow(10.0, uniform(lo, hi)); }
  /// A uniformly distributed unit quaternion (normalized 4-D Gaussian).
  template <class Scalar>
  Quaternion<Scalar> quaternion() {
    Vector<double, 4> q(normal(), normal(), normal(), normal());
    return (q / q.norm()).cast<Scalar>();
  }

 private:
  std::uint64_t state_;
};

/// Central-difference gradient of a scalar function of a fixed-size vector, step h per entry.
template <class F, class Vec>
Vec central_gradient(F&& f, const Vec& x, double h) {
  Vec g;
  for (int i = 0; i < x.size(); ++i) {
    Vec xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    g(i) = (f(xp) - f(xm)) / (2 * h);
  }
  return g;
}

/// Relative difference ‖a − b‖ / max(‖b‖, floor).
template <class A, class B>
double relative_error(const A& a, const B& b, double floor = 1e-300) {
  return double((a - b).norm()) / std::max(double(b.norm()), floor);
}

}  // namespace nlhinf::test
