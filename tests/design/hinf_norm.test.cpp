// design/hinf_norm.hpp: the H∞ norm against closed forms (a first-order lag, a second-order
// resonance over damping ratios on both sides of 1/√2, a feedthrough-dominated system), a MIMO
// block-diagonal system (the larger block's norm), and a dense frequency sweep of pseudo-random
// stable systems (never above the norm; its best point, refined, reaches it).
#include <catch2/catch.hpp>

#include <cmath>

#include <nlhinf/design/hinf_norm.hpp>

using namespace nlhinf;
using Catch::Matchers::WithinRel;

namespace {

Eigen::MatrixXd scalar(double v) { return Eigen::MatrixXd::Constant(1, 1, v); }

StateSpace resonance(double w, double zeta) {
  Eigen::MatrixXd a(2, 2), b(2, 1), c(1, 2);
  a << 0, 1, -w * w, -2 * zeta * w;
  b << 0, 1;
  c << w * w, 0;
  return {a, b, c, Eigen::MatrixXd::Zero(1, 1)};
}

double next(unsigned long long& state) {
  state = state * 6364136223846793005ULL + 1442695040888963407ULL;
  return static_cast<double>(state >> 11) / 4503599627370496.0 - 1.0;
}

}  // namespace

TEST_CASE("hinf norm: a first-order lag 1/(s + a) has norm 1/a at DC") {
  for (double a : {1e-3, 0.5, 2.0, 1e4}) {
    const HinfNorm n = hinf_norm({scalar(-a), scalar(1), scalar(1), scalar(0)});
    CHECK_THAT(n.norm, WithinRel(1 / a, 1e-12));
    CHECK(n.peak_rad_s == 0);
  }
}

TEST_CASE("hinf norm: a resonance w^2/(s^2 + 2 zeta w s + w^2) peaks at 1/(2 zeta sqrt(1 - zeta^2))") {
  for (double zeta : {0.01, 0.05, 0.1, 0.3, 0.6, 0.7, 0.75, 1.0, 2.0}) {
    INFO("zeta " << zeta);
    const HinfNorm n = hinf_norm(resonance(10, zeta));
    const bool peaked = zeta < 1 / std::sqrt(2.0);
    const double expected = peaked ? 1 / (2 * zeta * std::sqrt(1 - zeta * zeta)) : 1.0;
    CHECK_THAT(n.norm, WithinRel(expected, 3e-10));  // within the documented (1 + 2 tol)
    CHECK(n.norm <= expected * (1 + 1e-14));         // a lower bound: σ̄ at a frequency
    if (peaked && zeta < 0.5) CHECK_THAT(n.peak_rad_s, WithinRel(10 * std::sqrt(1 - 2 * zeta * zeta), 1e-4));
  }
}

TEST_CASE("hinf norm: feedthrough, block-diagonal MIMO, an unstable system, invalid data") {
  // 1 − 0.5/(s + 1): |G| rises from 0.5 at DC to 1 as ω → ∞.
  const HinfNorm d = hinf_norm({scalar(-1), scalar(1), scalar(-0.5), scalar(1)});
  CHECK_THAT(d.norm, WithinRel(1.0, 1e-12));
  CHECK(std::isinf(d.peak_rad_s));
  // diag(resonance ζ = 0.1 at 10 rad/s, 3/(s + 1)): max(5.0252, 3).
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3, 3), b = Eigen::MatrixXd::Zero(3, 2), c = Eigen::MatrixXd::Zero(2, 3);
  const StateSpace r = resonance(10, 0.1);
  a.topLeftCorner(2, 2) = r.a;
  b.topLeftCorner(2, 1) = r.b;
  c.topLeftCorner(1, 2) = r.c;
  a(2, 2) = -1;
  b(2, 1) = 1;
  c(1, 2) = 3;
  CHECK_THAT(hinf_norm({a, b, c, Eigen::MatrixXd::Zero(2, 2)}).norm,
             WithinRel(1 / (2 * 0.1 * std::sqrt(1 - 0.01)), 3e-10));
  CHECK(std::isinf(hinf_norm({scalar(0.1), scalar(1), scalar(1), scalar(0)}).norm));
  CHECK(std::isinf(hinf_norm(resonance(10, 0)).norm));  // undamped: on the axis, not Hurwitz
  CHECK(std::isnan(hinf_norm({scalar(-1), scalar(1), Eigen::MatrixXd::Zero(1, 2), scalar(0)}).norm));
}

TEST_CASE(
    "hinf norm: on pseudo-random stable systems no frequency of a dense sweep exceeds it, and the sweep's best "
    "reaches it") {
  unsigned long long state = 777;
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 2 + trial % 7, inputs = 1 + trial % 3, outputs = 1 + (trial / 3) % 3;
    Eigen::MatrixXd a(n, n), b(n, inputs), c(outputs, n), d(outputs, inputs);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) a(i, j) = 2 * next(state);
      for (int j = 0; j < inputs; ++j) b(i, j) = next(state);
      for (int j = 0; j < outputs; ++j) c(j, i) = next(state);
    }
    for (int i = 0; i < outputs; ++i)
      for (int j = 0; j < inputs; ++j) d(i, j) = 0.1 * next(state);
    // Shift A to be Hurwitz with some poles near the axis (sharp peaks).
    const Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
    const double abscissa = es.eigenvalues().real().maxCoeff();
    a -= (abscissa + 0.02 + 0.1 * (trial % 4)) * Eigen::MatrixXd::Identity(n, n);
    const StateSpace g{a, b, c, d};
    const HinfNorm norm = hinf_norm(g);
    INFO("trial " << trial << " n " << n << " norm " << norm.norm << " at " << norm.peak_rad_s);
    REQUIRE(std::isfinite(norm.norm));
    double best = detail::largest_singular_value_at(g, 0), best_w = 0;
    for (double w = 1e-3; w < 1e3; w *= 1.002) {
      const double v = detail::largest_singular_value_at(g, w);
      CHECK(v <= norm.norm * (1 + 1e-12));
      if (v > best) best = v, best_w = w;
    }
    // Golden-section refinement of the sweep's best point.
    double lo = best_w / 1.002, hi = best_w * 1.002;
    for (int i = 0; i < 100 && best_w > 0; ++i) {
      const double m1 = hi - 0.618 * (hi - lo), m2 = lo + 0.618 * (hi - lo);
      if (detail::largest_singular_value_at(g, m1) > detail::largest_singular_value_at(g, m2))
        hi = m2;
      else
        lo = m1;
    }
    if (best_w > 0) best = std::max(best, detail::largest_singular_value_at(g, 0.5 * (lo + hi)));
    best = std::max(best, Eigen::JacobiSVD<Eigen::MatrixXd>(d).singularValues()(0));  // ω → ∞
    CHECK(best >= norm.norm * (1 - 1e-8));
  }
}
