// gust/disturbance.hpp: Eq. (56) as printed (ERRATA 11) — against a component-wise expression,
// what it exactly is (the change of the gyroscopic terms of Eq. 12), and its true algebraic
// structure (linear part plus a quadratic part, not linear).
#include <catch2/catch.hpp>

#include "nlhinf/gust/disturbance.hpp"
#include "support/test_support.hpp"

using namespace nlhinf;
using V3 = Vector3<double>;
using V6 = Vector6<double>;

namespace {

struct Case {
  V3 velocity, rate;  // Σ, Ω (totals)
  V6 gust;            // [Δσ; Δω]
};

Case sample(test::Random& rng, const Trim<double>& trim) {
  // Totals around the F-16 trim; gusts of thunderstorm size (tens of ft/s, ~0.1 rad/s).
  return Case{V3(trim.velocity + rng.vector3<double>(100)), V3(trim.body_rate + rng.vector3<double>(0.5)),
              (V6() << rng.vector3<double>(30), rng.vector3<double>(0.2)).finished()};
}

/// Eq. (56) written out component by component (S(k) of Eq. 7 expanded by hand).
V6 component_wise(double m, const Matrix3<double>& i, const V3& w0, const V3& sig, const V3& om, const V6& g) {
  const double du = g(0), dv = g(1), dw = g(2), dp = g(3), dq = g(4), dr = g(5);
  const double p = om(0) + dp, q = om(1) + dq, r = om(2) + dr;  // Ω + Δω
  const double u = sig(0), v = sig(1), w = sig(2);
  // −m S(Ω+Δω) Δσ + m S(Σ) Δω
  const double dx = -m * (q * dw - r * dv) + m * (v * dr - w * dq);
  const double dy = -m * (r * du - p * dw) + m * (w * dp - u * dr);
  const double dz = -m * (p * dv - q * du) + m * (u * dq - v * dp);
  // h = I_M Ω0, k = I_M Δω: S(h) Δω − S(Ω+Δω) k
  const double h1 = i(0, 0) * w0(0) + i(0, 1) * w0(1) + i(0, 2) * w0(2);
  const double h2 = i(1, 0) * w0(0) + i(1, 1) * w0(1) + i(1, 2) * w0(2);
  const double h3 = i(2, 0) * w0(0) + i(2, 1) * w0(1) + i(2, 2) * w0(2);
  const double k1 = i(0, 0) * dp + i(0, 1) * dq + i(0, 2) * dr;
  const double k2 = i(1, 0) * dp + i(1, 1) * dq + i(1, 2) * dr;
  const double k3 = i(2, 0) * dp + i(2, 1) * dq + i(2, 2) * dr;
  const double dl = (h2 * dr - h3 * dq) - (q * k3 - r * k2);
  const double dm = (h3 * dp - h1 * dr) - (r * k1 - p * k3);
  const double dn = (h1 * dq - h2 * dp) - (p * k2 - q * k1);
  return (V6() << dx, dy, dz, dl, dm, dn).finished();
}

}  // namespace

TEST_CASE("Eq. (56) equals its component-wise expression at random states and gusts") {
  const auto body = test::f16();
  const auto trim = test::f16_trim();
  test::Random rng(56);
  for (int n = 0; n < 1000; ++n) {
    const Case c = sample(rng, trim);
    const V6 d = gust_disturbance(body, trim, c.velocity, c.rate, c.gust);
    const V6 e = component_wise(body.mass(), body.inertia(), trim.body_rate, c.velocity, c.rate, c.gust);
    // Terms up to m|Σ||Δω| ≈ 636·600·0.3 ≈ 1e5 lbf and ‖I_M‖|Ω||Δω| ≈ 6e4 ft·lbf; rounding 1e-11 relative.
    CHECK((d - e).norm() <= 1e-12 * (e.norm() + 1e5));
  }
}

TEST_CASE("Eq. (56): d_sigma is exactly the change of -m S(Omega) Sigma when Sigma, Omega gain the gust (Eq. 12a)") {
  const auto body = test::f16();
  const auto trim = test::f16_trim();
  test::Random rng(12);
  for (int n = 0; n < 200; ++n) {
    const Case c = sample(rng, trim);
    const V3 ds = c.gust.head<3>(), dw = c.gust.tail<3>();
    const V3 change =
        -body.mass() * cross(V3(c.rate + dw), V3(c.velocity + ds)) + body.mass() * cross(c.rate, c.velocity);
    const V6 d = gust_disturbance(body, trim, c.velocity, c.rate, c.gust);
    CHECK((d.head<3>() - change).norm() <= 1e-11 * change.norm() + 1e-7);
  }
}

TEST_CASE(
    "Eq. (56) as printed (ERRATA 11): d_omega is the exact change of -S(Omega) I_M Omega only at Omega = Omega0") {
  // Printed: S(I_M Ω0)Δω − S(Ω + Δω) I_M Δω. Exact change of −Ω × I_M Ω (Eq. 12b) when Ω → Ω + Δω:
  // −Δω × I_M Ω − Ω × I_M Δω − Δω × I_M Δω. They differ by Δω × I_M (Ω − Ω0) = Δω × I_M ω:
  // zero at Ω = Ω0, not otherwise. nlhinf implements the printed form (Σ, Ω total, Ω0 trim).
  const auto body = test::f16();
  const auto trim = test::f16_trim();
  const Matrix3<double>& im = body.inertia();
  test::Random rng(11);
  for (int n = 0; n < 200; ++n) {
    Case c = sample(rng, trim);
    const V3 dw = c.gust.tail<3>();
    auto exact_change = [&](const V3& rate) {
      return V3(-cross(V3(rate + dw), V3(im * V3(rate + dw))) + cross(rate, V3(im * rate)));
    };
    const V6 at_trim = gust_disturbance(body, trim, c.velocity, trim.body_rate, c.gust);
    CHECK((at_trim.tail<3>() - exact_change(trim.body_rate)).norm() <=
          1e-10 * exact_change(trim.body_rate).norm() + 1e-8);
    const V6 off_trim = gust_disturbance(body, trim, c.velocity, c.rate, c.gust);
    const V3 omega = c.rate - trim.body_rate;  // ω, the rate deviation
    const V3 predicted_gap = cross(dw, V3(im * omega));
    CHECK((off_trim.tail<3>() - exact_change(c.rate) - predicted_gap).norm() <= 1e-10 * (predicted_gap.norm() + 1e3));
    CHECK(predicted_gap.norm() > 1.0);  // the gap is real (≈ ‖I_M‖ |ω| |Δω|), not rounding
  }
}

TEST_CASE(
    "Eq. (56) is a linear plus a quadratic form in the gust: d(a g) = a L g + a^2 Q(g), linear in Delta sigma alone") {
  // L = [[−m S(Ω), m S(Σ)], [0, S(I_M Ω0) − S(Ω) I_M]] (fixed Σ, Ω), Q(g) = [−m Δω × Δσ; −Δω × I_M Δω].
  const auto body = test::f16();
  const auto trim = test::f16_trim();
  const double m = body.mass();
  const Matrix3<double>& im = body.inertia();
  test::Random rng(3);
  for (int n = 0; n < 200; ++n) {
    const Case c = sample(rng, trim);
    Matrix6<double> lin = Matrix6<double>::Zero();
    lin.topLeftCorner<3, 3>() = -m * cross_product_matrix(c.rate);
    lin.topRightCorner<3, 3>() = m * cross_product_matrix(c.velocity);
    lin.bottomRightCorner<3, 3>() = cross_product_matrix(V3(im * trim.body_rate)) - cross_product_matrix(c.rate) * im;
    const V3 ds = c.gust.head<3>(), dw = c.gust.tail<3>();
    const V6 quad = (V6() << -m * cross(dw, ds), -cross(dw, V3(im * dw))).finished();
    for (const double a : {-1.0, 0.5, 1.0, 3.0}) {
      const V6 d = gust_disturbance(body, trim, c.velocity, c.rate, V6(a * c.gust));
      const V6 model = a * lin * c.gust + a * a * quad;
      CHECK((d - model).norm() <= 1e-11 * model.norm() + 1e-7);
    }
    // The quadratic part is not negligible, so Eq. (56) is not linear in [Δσ; Δω] ...
    const V6 d1 = gust_disturbance(body, trim, c.velocity, c.rate, c.gust);
    const V6 d2 = gust_disturbance(body, trim, c.velocity, c.rate, V6(2 * c.gust));
    CHECK((d2 - 2 * d1).norm() > 1e-6 * d1.norm());
    // ... but it is linear in Δσ when Δω = 0 (pure translational gust).
    const V6 only_sigma = (V6() << ds, V3::Zero()).finished();
    const V6 t1 = gust_disturbance(body, trim, c.velocity, c.rate, only_sigma);
    const V6 t2 = gust_disturbance(body, trim, c.velocity, c.rate, V6(2 * only_sigma));
    CHECK((t2 - 2 * t1).norm() <= 1e-12 * t1.norm());
    CHECK(t1.tail<3>().isZero(0));  // a translational gust exerts no moment in Eq. (56)
  }
}

TEST_CASE("Eq. (56) in float matches double to float precision (smoke)") {
  const auto body = test::f16();
  const auto trim = test::f16_trim();
  const auto bodyf = test::f16<float>();
  const auto trimf = test::f16_trim<float>();
  test::Random rng(9);
  const Case c = sample(rng, trim);
  const V6 d = gust_disturbance(body, trim, c.velocity, c.rate, c.gust);
  const Vector6<float> f = gust_disturbance(bodyf, trimf, Vector3<float>(c.velocity.cast<float>()),
                                            Vector3<float>(c.rate.cast<float>()), Vector6<float>(c.gust.cast<float>()));
  CHECK((f.cast<double>() - d).norm() <= 1e-5 * d.norm());
}
