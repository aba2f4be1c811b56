// Mode 1, velocity + body rate (Sec. IV): Eqs. (16), (19), (21), (23), (25), (28)-(31).
#include <catch2/catch.hpp>

#include "nlhinf/control/velocity_body_rate.hpp"
#include "support/lemma1.hpp"
#include "support/test_support.hpp"

using namespace nlhinf;
using Mode = VelocityBodyRateModed;
using State = Mode::State;

namespace {
test::Problem<double> f16_problem() { return {test::f16(), test::f16_trim(), test::paper_weights()}; }
// A Lynx in forward flight with a turn rate, to exercise mode 1 on a second, very different inertia.
test::Problem<double> lynx_problem() {
  return {test::lynx(), Trim<double>{Vector3<double>(150, 5, 10), Vector3<double>(0.05, 0.1, -0.05)},
          test::paper_weights()};
}

// `factor` × the reference gains (Cσ bound of Eq. 30a, Cω bound of Eq. 30b at 1.01 × that):
// factor 1.01 is "1 % above the bounds"; a factor below 1 gives gains below both.
ControlGains<double> gains_at(const test::Problem<double>& p, double factor) {
  const double cs = Mode::c_sigma_bound(p.body, p.weights);
  return {factor * cs, factor * Mode::c_omega_bound(p.body, p.trim, p.weights, 1.01 * cs), 0.0};
}

Mode make(const test::Problem<double>& p, const ControlGains<double>& g) {
  const auto r = Mode::create(p.body, p.trim, p.weights, g);
  REQUIRE(r.ok());
  return r.value();
}

// σ and ω of independent, log-uniform magnitudes (sometimes zero) in the problem's units.
State random_state(test::Random& rng, double velocity_scale, double rate_scale) {
  State x;
  x.head<3>() = rng.uniform() < 0.1 ? Vector3<double>::Zero()
                                    : Vector3<double>(rng.vector3<double>(1) * velocity_scale * rng.log_uniform(-4, 0));
  x.tail<3>() = rng.uniform() < 0.1 ? Vector3<double>::Zero()
                                    : Vector3<double>(rng.vector3<double>(1) * rate_scale * rng.log_uniform(-4, 0));
  if (x.isZero(0)) x(0) = velocity_scale;
  return x;
}

struct Case {
  const char* name;
  test::Problem<double> problem;
  double velocity_scale, rate_scale;
};
std::vector<Case> cases() {
  const auto f16 = f16_problem(), lynx = lynx_problem();
  const auto f16n = test::normalized(f16, 500.0), lynxn = test::normalized(lynx, 150.0);
  return {{"F-16 physical", f16, 500, 3},
          {"F-16 normalized", f16n, 1, 3 * 9.96 / 500},
          {"Lynx physical", lynx, 150, 3},
          {"Lynx normalized", lynxn, 1, 3 * lynx.body.radius_of_gyration() / 150}};
}
}  // namespace

TEST_CASE("Eq. (25): the Lyapunov gradient matches central differences") {
  const Mode mode = make(f16_problem(), {20.0, 4e5, 0});
  test::Random rng(25);
  for (int i = 0; i < 200; ++i) {
    const State x = random_state(rng, 500, 3);
    // E is quadratic: central differences are exact but for rounding, ≈ ε E / h.
    const State fd = test::central_gradient([&](const State& y) { return mode.lyapunov(y); }, x, 1e-3);
    CHECK(test::relative_error(fd, mode.lyapunov_gradient(x)) < 1e-7);
  }
}

TEST_CASE("Eq. (31) is Eq. (6): u = -(1/rho_u^2) g2^T dE/dx") {
  auto p = f16_problem();
  p.weights.rho_u = 0.7;  // a non-unit ρu, so a missing 1/ρu² would show
  const Mode mode = make(p, {30.0, 5e5, 0});
  test::Random rng(31);
  for (int i = 0; i < 200; ++i) {
    const State x = random_state(rng, 500, 3);
    const Mode::Control from_lemma =
        -mode.input_matrix().transpose() * mode.lyapunov_gradient(x) / (p.weights.rho_u * p.weights.rho_u);
    CHECK(test::relative_error(mode.control(x), from_lemma) < 1e-14);
    CHECK(test::relative_error(Vector3<double>(mode.control(x).head<3>()),
                               Vector3<double>(-30.0 / 0.49 * x.head<3>())) < 1e-14);
  }
}

TEST_CASE("Eq. (16): the mode's dynamics is Eq. (14) with u and d") {
  const auto p = f16_problem();
  const Mode mode = make(p, {30.0, 5e5, 0});
  test::Random rng(16);
  for (int i = 0; i < 200; ++i) {
    const State x = random_state(rng, 500, 3);
    const Vector6<double> u = rng.vector<double, 6>(1e5), d = rng.vector<double, 6>(1e5);
    const auto ref =
        perturbation_dynamics(p.body, p.trim, Vector3<double>(x.head<3>()), Vector3<double>(x.tail<3>()),
                              Vector3<double>(u.head<3>() + d.head<3>()), Vector3<double>(u.tail<3>() + d.tail<3>()));
    Vector6<double> expected;
    expected << ref.velocity, ref.body_rate;
    CHECK(test::relative_error(mode.dynamics(x, u, d), expected) < 1e-12);
  }
}

TEST_CASE("Eqs. (26)-(28): the HJPDI left-hand side (Eq. 23) equals x^T M x exactly") {
  // The ω-dependent terms of A11(ω), A22(ω) vanish in the quadratic form (Sec. IV), so the
  // nonlinear HJPDI is exactly the quadratic form of the constant M, for any gains.
  for (const auto& c : cases()) {
    INFO(c.name);
    const Mode mode = make(c.problem, gains_at(c.problem, 0.7));
    const Matrix6<double> m = mode.certificate_matrix();
    test::Random rng(26);
    for (int i = 0; i < 500; ++i) {
      const State x = random_state(rng, c.velocity_scale, c.rate_scale);
      const double quad = x.dot(m * x);
      // Terms of size |M| |x|² cancel; compare against that scale.
      const double scale = m.cwiseAbs().maxCoeff() * x.squaredNorm();
      CHECK(std::abs(mode.hjpdi(x) - quad) <= 1e-12 * scale);
    }
  }
}

TEST_CASE("Gains 1% above the Eq. (30) bounds: lambda_max(M) < 0 and the HJPDI < 0 at 10000 random states") {
  for (const auto& c : cases()) {
    INFO(c.name);
    const Mode mode = make(c.problem, gains_at(c.problem, 1.01));
    CHECK(mode.certificate().lambda_max < 0);
    CHECK(mode.schur_test().negative_definite());
    test::Random rng(30);
    int violations = 0;
    for (int i = 0; i < 10000; ++i) violations += mode.hjpdi(random_state(rng, c.velocity_scale, c.rate_scale)) >= 0;
    CHECK(violations == 0);
  }
}

TEST_CASE("Gains well below the bounds: a state where the HJPDI is >= 0 exists") {
  for (const auto& c : cases()) {
    INFO(c.name);
    const Mode mode = make(c.problem, gains_at(c.problem, 0.5));
    const auto cert = mode.certificate();
    CHECK(cert.lambda_max > 0);
    // With Cσ below Eq. (30a), M11 ≻ 0: a pure velocity error is such a state, and there the
    // HJPDI is exactly σᵀ M11 σ.
    State sigma_only = State::Zero();
    sigma_only(0) = c.velocity_scale;
    CHECK(mode.hjpdi(sigma_only) > 0);
    CHECK(mode.hjpdi(sigma_only) == Approx(sigma_only.dot(cert.matrix * sigma_only)).epsilon(1e-12));
    // Rayleigh: no state exceeds λmax(M) |x|², and this one is within the bound.
    CHECK(mode.hjpdi(sigma_only) / sigma_only.squaredNorm() <= cert.lambda_max * (1 + 1e-12));
  }
}

TEST_CASE("Eq. (30a) is the exact threshold of M11 < 0 (Eq. 29a)") {
  for (const auto& c : cases()) {
    INFO(c.name);
    const double bound = Mode::c_sigma_bound(c.problem.body, c.problem.weights);
    const double cw = gains_at(c.problem, 2.0).c_omega;
    CHECK(make(c.problem, {bound * (1 + 1e-9), cw, 0}).schur_test().lambda_max_leading < 0);
    CHECK(make(c.problem, {bound * (1 - 1e-9), cw, 0}).schur_test().lambda_max_leading > 0);
  }
}

TEST_CASE("Eq. (30b) is sufficient, not necessary: M < 0 holds below it (Sec. IV remark)") {
  // "the preceding two inequalities do not necessarily determine the lowest bounds": bisect the
  // smallest Cω with λmax(M) < 0 at the same Cσ and check it lies below Eq. (30b).
  for (const auto& c : cases()) {
    INFO(c.name);
    const auto g = gains_at(c.problem, 1.01);
    const double bound = g.c_omega / 1.01;
    double lo = 1e-6 * bound, hi = bound;
    REQUIRE(make(c.problem, {g.c_sigma, hi, 0}).certificate().lambda_max < 0);
    for (int k = 0; k < 200 && hi - lo > 1e-12 * bound; ++k) {
      const double mid = 0.5 * (lo + hi);
      (make(c.problem, {g.c_sigma, mid, 0}).certificate().lambda_max < 0 ? hi : lo) = mid;
    }
    CHECK(hi < bound);
    CHECK(hi > 0.3 * bound);  // but the norm bound is not absurdly conservative
  }
}

TEST_CASE("Eq. (29) via Eq. (10) agrees with the sign of lambda_max(M) for random gains") {
  const auto p = test::normalized(f16_problem(), 500.0);
  test::Random rng(29);
  int feasible = 0;
  for (int i = 0; i < 2000; ++i) {
    const auto g = gains_at(p, 1.0);
    const Mode mode = make(p, {g.c_sigma * rng.uniform(0.5, 2.0), g.c_omega * rng.uniform(0.2, 2.0), 0});
    const double lmax = mode.certificate().lambda_max;
    if (std::abs(lmax) < 1e-9) continue;
    CHECK(mode.schur_test().negative_definite() == (lmax < 0));
    feasible += lmax < 0;
  }
  CHECK(feasible > 200);
  CHECK(feasible < 1800);
}

TEST_CASE("Lemma 1 dissipation identity: dE/dt + |z|^2/2 - gamma^2 |d|^2/2 = HJPDI - gamma^2 |d - d*|^2/2") {
  // With u = −ρu⁻² g2ᵀ∂E and the worst disturbance d* = γ⁻² g1ᵀ∂E, completing squares (proof of
  // Lemma 1) gives this identity for every d; HJPDI < 0 therefore bounds the L2 gain by γ.
  for (const auto& c : cases()) {
    INFO(c.name);
    const Mode mode = make(c.problem, gains_at(c.problem, 1.3));
    const auto& w = c.problem.weights;
    test::Random rng(5);
    for (int i = 0; i < 500; ++i) {
      const State x = random_state(rng, c.velocity_scale, c.rate_scale);
      const auto identity = test::dissipation_identity(mode, x, test::disturbance_near_worst(mode, x, rng), w);
      CHECK(std::abs(identity.lhs - identity.rhs) <= 1e-12 * identity.scale);
      CHECK(identity.lhs < 0);
    }
  }
}

TEST_CASE(
    "Lemma 1 (3) with g1 g1^T (ERRATA 6): along the closed loop, dE/dt < -dE^T(g1g1^T/g^2 + g2g2^T/ru^2)dE/2 - "
    "h1^2/2") {
  for (const auto& c : cases()) {
    INFO(c.name);
    const Mode mode = make(c.problem, gains_at(c.problem, 1.05));
    const auto& w = c.problem.weights;
    const Matrix6<double> g = mode.input_matrix();
    test::Random rng(6);
    for (int i = 0; i < 2000; ++i) {
      const State x = random_state(rng, c.velocity_scale, c.rate_scale);
      const State p = mode.lyapunov_gradient(x);
      const double de_dt = p.dot(mode.dynamics(x, mode.control(x), Mode::Disturbance::Zero()));
      const double bound =
          -0.5 * p.dot((g * g.transpose() / (w.gamma * w.gamma) + g * g.transpose() / (w.rho_u * w.rho_u)) * p) -
          0.5 * mode.performance(x).squared();
      CHECK(de_dt < bound);
      CHECK(de_dt < 0);
    }
  }
}

TEST_CASE("Mode 1 refuses gamma <= rho_u, non-positive gains and a NaN trim") {
  auto p = f16_problem();
  CHECK(Mode::create(p.body, p.trim, p.weights, {1, 1, 0}).ok());
  CHECK(Mode::create(p.body, p.trim, p.weights, {0, 1, 0}).status() == Status::non_positive_gain);
  CHECK(Mode::create(p.body, p.trim, p.weights, {1, -1, 0}).status() == Status::non_positive_gain);
  CHECK(Mode::create(p.body, p.trim, p.weights, {std::nan(""), 1, 0}).status() == Status::non_finite_input);
  auto w = p.weights;
  w.gamma = 1;
  CHECK(Mode::create(p.body, p.trim, w, {1, 1, 0}).status() == Status::gamma_not_above_rho_u);
  CHECK(std::isinf(Mode::c_sigma_bound(p.body, w)));
  auto t = p.trim;
  t.velocity(1) = std::nan("");
  CHECK(Mode::create(p.body, t, p.weights, {1, 1, 0}).status() == Status::non_finite_input);
  // Below the Cσ bound no Cω can make M ≺ 0: Eq. (30b) reports +∞.
  CHECK(std::isinf(Mode::c_omega_bound(p.body, p.trim, p.weights, 0.5 * Mode::c_sigma_bound(p.body, p.weights))));
}

TEMPLATE_TEST_CASE("Mode 1 in float and double: bounds certify, law matches", "", float, double) {
  using S = TestType;
  const auto body = test::f16<S>();
  const auto trim = test::f16_trim<S>();
  const auto n = Normalization<S>::create(body, S(500)).value();
  const auto nb = n.normalize(body);
  const auto nt = n.normalize(trim);
  const auto w = test::paper_weights<S>();
  const S cs = S(1.01) * VelocityBodyRateMode<S>::c_sigma_bound(nb, w);
  const S cw = S(1.01) * VelocityBodyRateMode<S>::c_omega_bound(nb, nt, w, cs);
  CHECK(double(cs) == Approx(1.01 * 0.816497).epsilon(1e-5));
  const auto mode = VelocityBodyRateMode<S>::create(nb, nt, w, {cs, cw, S(0)}).value();
  CHECK(mode.certificate().lambda_max < S(0));
  const Vector6<S> x = (Vector6<S>() << S(0.1), S(-0.2), S(0.05), S(0.01), S(0.02), S(-0.03)).finished();
  CHECK(mode.hjpdi(x) < S(0));
  CHECK(double(mode.control(x)(0)) == Approx(-0.1 * double(cs)).epsilon(1e-6));
}
