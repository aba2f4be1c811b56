// Mode 2, velocity + attitude (Sec. V): Eqs. (35)-(45), with ERRATA 1-3.
#include <catch2/catch.hpp>

#include "nlhinf/control/velocity_attitude.hpp"
#include "support/lemma1.hpp"
#include "support/test_support.hpp"

using namespace nlhinf;
using Mode = VelocityAttitudeModed;
using State = Mode::State;
using V3 = Vector3<double>;

namespace {
constexpr double pi = 3.14159265358979323846;

test::Problem<double> f16_problem() {
  return {test::f16(), Trim<double>{V3(500, 20, 2), V3::Zero()}, test::paper_weights()};
}
test::Problem<double> lynx_problem() {
  return {test::lynx(), Trim<double>{V3(150, 5, 10), V3::Zero()}, test::paper_weights()};
}

// Gains `factor` × the bounds of Eq. (43): Cσ (43b), Cωε (43a), then Cω (43c) at those values.
ControlGains<double> gains_at(const test::Problem<double>& p, double factor) {
  const double cs = factor * Mode::c_sigma_bound(p.body, p.weights);
  const double ce = factor * Mode::c_omega_eps_bound(p.weights);
  return {cs, factor * Mode::c_omega_bound(p.body, p.trim, p.weights, cs, ce), ce};
}

Mode make(const test::Problem<double>& p, const ControlGains<double>& g) {
  const auto r = Mode::create(p.body, p.trim, p.weights, g);
  REQUIRE(r.ok());
  return r.value();
}

// Independent log-uniform magnitudes for σ and ω, a uniform random attitude; each block is
// sometimes exactly zero (or the identity attitude) so the axes of the state space are probed.
State random_state(test::Random& rng, double velocity_scale, double rate_scale) {
  const V3 s = rng.uniform() < 0.15 ? V3::Zero() : V3(rng.vector3<double>(1) * velocity_scale * rng.log_uniform(-4, 0));
  const V3 w = rng.uniform() < 0.15 ? V3::Zero() : V3(rng.vector3<double>(1) * rate_scale * rng.log_uniform(-4, 0));
  Quaternion<double> q = rng.quaternion<double>();
  if (rng.uniform() < 0.15) q = identity_quaternion<double>();
  if (rng.uniform() < 0.15) {  // small attitude errors
    const double angle = rng.log_uniform(-6, -1);
    V3 axis = rng.vector3<double>(1).normalized();
    q << std::cos(angle / 2), std::sin(angle / 2) * axis;
  }
  State x = attitude_state(Deviation<double>{s, w, q});
  if (s.isZero(0) && w.isZero(0) && q.tail<3>().isZero(0)) x(0) = velocity_scale;
  return x;
}

struct Case {
  const char* name;
  test::Problem<double> problem;
  double velocity_scale, rate_scale;
};
std::vector<Case> cases() {
  const auto f16 = f16_problem(), lynx = lynx_problem();
  return {{"F-16 physical", f16, 500, 3},
          {"F-16 normalized", test::normalized(f16, 500.0), 1, 0.06},
          {"Lynx physical", lynx, 150, 3},
          {"Lynx normalized", test::normalized(lynx, 150.0), 1, 0.12}};
}
}  // namespace

TEST_CASE("Eq. (39) corrected: the Lyapunov gradient matches central differences") {
  const Mode mode = make(f16_problem(), {25.0, 1.1e6, 4.0});
  test::Random rng(39);
  for (int i = 0; i < 200; ++i) {
    const State x = random_state(rng, 500, 3);
    // E is quadratic in (σ, ε, ω) and linear in η: central differences exact but for rounding.
    const State fd = test::central_gradient([&](const State& y) { return mode.lyapunov(y); }, x, 1e-4);
    const State g = mode.lyapunov_gradient(x);
    CHECK((fd - g).norm() <= 1e-7 * (g.norm() + std::abs(mode.lyapunov(x))));
  }
}

TEST_CASE("ERRATA 1: only E with m_s (Eq. 39 corrected) gives the law of Eq. (45) through Eq. (6)") {
  auto p = f16_problem();
  p.weights.rho_u = 0.8;
  const Mode mode = make(p, {25.0, 1.1e6, 4.0});
  const double k = 1 / (0.8 * 0.8);
  test::Random rng(45);
  for (int i = 0; i < 200; ++i) {
    const State x = random_state(rng, 500, 3);
    const Mode::Control from_lemma = -k * mode.input_matrix().transpose() * mode.lyapunov_gradient(x);
    CHECK(test::relative_error(mode.control(x), from_lemma, 1e-300) < 1e-14);
    // Eq. (45) in closed form.
    CHECK(test::relative_error(V3(mode.control(x).tail<3>()),
                               V3(-k * (1.1e6 * x.segment<3>(7) + 4.0 * x.segment<3>(3))), 1e-300) < 1e-14);
    // Eq. (39) as printed (½ Cσ σᵀσ, no m_s) would give u_σ = −Cσ σ / (m_s ρu²), not Eq. (45a).
    const V3 printed_u_sigma = -k * x.segment<3>(0) * 25.0 / p.body.mass();
    if (!x.segment<3>(0).isZero(0)) CHECK(test::relative_error(printed_u_sigma, V3(mode.control(x).head<3>())) > 0.99);
  }
}

TEST_CASE("Eq. (40): Eq. (39) substituted into the HJPDI (38) gives the printed expression") {
  // Eq. (40), implemented independently from the paper's text, with Cη of Eq. (41).
  for (const auto& c : cases()) {
    INFO(c.name);
    const auto& p = c.problem;
    // Any positive gains: Cσ below its bound too (Eq. 40 is an identity, not a bound).
    auto g = gains_at(p, 1.2);
    g.c_sigma *= 0.5;
    const Mode mode = make(p, g);
    const double kappa = p.weights.hjpdi_coefficient(), m = p.body.mass();
    const double c_eta = g.c_omega * g.c_omega_eps * (-kappa);  // Eq. (41)
    const Matrix3<double>& im = p.body.inertia();
    test::Random rng(40);
    for (int i = 0; i < 500; ++i) {
      const State x = random_state(rng, c.velocity_scale, c.rate_scale);
      const V3 s = x.segment<3>(0), e = x.segment<3>(3), w = x.segment<3>(7);
      const double eta = x(6);
      const double eq40 =
          g.c_sigma * m * s.dot(cross_product_matrix(p.trim.velocity) * w) +
          0.5 * g.c_omega_eps * w.dot(im * (eta * Matrix3<double>::Identity() + cross_product_matrix(e)) * w) +
          g.c_omega_eps * w.dot(cross_product_matrix(e) * im * w) + c_eta * e.dot(w) +
          0.5 * kappa *
              (g.c_sigma * g.c_sigma * s.squaredNorm() + g.c_omega * g.c_omega * w.squaredNorm() +
               2 * g.c_omega * g.c_omega_eps * w.dot(e) + g.c_omega_eps * g.c_omega_eps * e.squaredNorm()) +
          0.25 * m * p.weights.rho_sigma * s.squaredNorm() + 0.25 * p.weights.rho_omega * w.dot(im * w) +
          2 * p.weights.rho_eta * std::pow(std::acos(std::min(1.0, std::abs(eta))), 2);
      const double scale = mode.certificate_matrix().cwiseAbs().maxCoeff() * (x.squaredNorm() + 1);
      // acos near |η| = 1 loses ~sqrt(ε) relative in the angle; the term is ≤ 2ρη(π/2)².
      CHECK(std::abs(mode.hjpdi(x) - eq40) <= 1e-12 * scale + 1e-7 * p.weights.rho_eta);
    }
  }
}

TEST_CASE("Sec. V observation 1: |eta I + S(eps)| = 1, |S(eps) I_M| <= |I_M|, 2 arccos|eta| <= pi |eps|") {
  const auto body = test::f16();
  test::Random rng(401);
  for (int i = 0; i < 2000; ++i) {
    const Quaternion<double> q = rng.quaternion<double>();
    const V3 e = q.tail<3>();
    const Matrix3<double> a = q(0) * Matrix3<double>::Identity() + cross_product_matrix(e);
    // AᵀA = η²I + ‖ε‖²I − εεᵀ = I − εεᵀ (unit q), with eigenvalues 1, 1, η²: ‖A‖₂ = 1.
    CHECK((a.transpose() * a - (Matrix3<double>::Identity() - e * e.transpose())).norm() < 1e-15);
    const Matrix3<double> si = cross_product_matrix(e) * body.inertia();
    CHECK(std::sqrt(detail::largest_eigenvalue((si.transpose() * si).eval())) <= body.inertia_norm() * (1 + 1e-12));
    CHECK(2 * std::acos(std::min(1.0, std::abs(q(0)))) <= pi * e.norm() + 1e-12);  // Jordan's inequality
  }
}

TEST_CASE("Eq. (42) bounds the HJPDI: LHS(x) <= [sigma, eps, omega]^T A [sigma, eps, omega] at random states") {
  // The bounding steps of Sec. V hold for any positive gains with Cη of Eq. (41).
  for (const auto& c : cases()) {
    INFO(c.name);
    test::Random rng(42);
    for (int k = 0; k < 5; ++k) {
      const auto base = gains_at(c.problem, 1.5);
      const Mode mode = make(c.problem, {base.c_sigma * rng.uniform(0.3, 3), base.c_omega * rng.uniform(0.3, 3),
                                         base.c_omega_eps * rng.uniform(0.3, 3)});
      const Matrix<double, 9, 9> a = mode.certificate_matrix();
      for (int i = 0; i < 1000; ++i) {
        const State x = random_state(rng, c.velocity_scale, c.rate_scale);
        Vector<double, 9> y;
        y << x.segment<3>(0), x.segment<3>(3), x.segment<3>(7);
        const double scale = a.cwiseAbs().maxCoeff() * (y.squaredNorm() + 1e-300);
        CHECK(mode.hjpdi(x) <= y.dot(a * y) + 1e-12 * scale);
      }
    }
  }
}

TEST_CASE("Eqs. (43a), (43b) and corrected (43c) are the exact thresholds of A < 0 in Eq. (42)") {
  for (const auto& c : cases()) {
    INFO(c.name);
    const auto& p = c.problem;
    const auto g = gains_at(p, 1.2);
    const double cs_b = Mode::c_sigma_bound(p.body, p.weights);
    const double ce_b = Mode::c_omega_eps_bound(p.weights);
    const double cw_b = Mode::c_omega_bound(p.body, p.trim, p.weights, g.c_sigma, g.c_omega_eps);
    // λmax of the [σ; ω] block is resolved to ≈ ε‖A‖, and ‖A‖ ≈ Cω² is 10¹² in physical units:
    // a relative step of 1e-6 moves λmax by ≈ 1e-6 |A33|, far above that rounding.
    const double up = 1 + 1e-6, down = 1 - 1e-6;
    // (43c): with Cσ, Cωε above their bounds, λmax(A) changes sign exactly at the bound.
    CHECK(make(p, {g.c_sigma, cw_b * up, g.c_omega_eps}).certificate().lambda_max < 0);
    CHECK(make(p, {g.c_sigma, cw_b * down, g.c_omega_eps}).certificate().lambda_max > 0);
    // (43a): A22 changes sign at the Cωε bound (Cω recomputed at each Cωε so A33 stays < 0).
    for (const double f : {up, down}) {
      const double ce = ce_b * f;
      const double cw = 1.2 * Mode::c_omega_bound(p.body, p.trim, p.weights, g.c_sigma, ce);
      CHECK((make(p, {g.c_sigma, cw, ce}).certificate().lambda_max < 0) == (f > 1));
    }
    // (43b) (ERRATA 2: ρ_s is ρu): A11 changes sign at the Cσ bound.
    CHECK(make(p, {cs_b * up, g.c_omega, g.c_omega_eps}).schur_test().lambda_max_leading < 0);
    CHECK(make(p, {cs_b * down, g.c_omega, g.c_omega_eps}).schur_test().lambda_max_leading > 0);
  }
}

TEST_CASE("ERRATA 3: Eq. (43c) as printed (root over the prefactor only) is not the threshold of Eq. (42)") {
  for (const auto& c : cases()) {
    INFO(c.name);
    const auto& p = c.problem;
    const auto g = gains_at(p, 1.1);
    const double kappa = p.weights.hjpdi_coefficient(), m = p.body.mass();
    const double bracket = (3 * g.c_omega_eps + p.weights.rho_omega / 2) * p.body.inertia_norm() -
                           2 * m * m * p.trim.velocity.squaredNorm() * g.c_sigma * g.c_sigma /
                               (2 * kappa * g.c_sigma * g.c_sigma + m * p.weights.rho_sigma);
    const double printed = std::sqrt(p.weights.bound_factor()) * bracket;
    const double corrected = Mode::c_omega_bound(p.body, p.trim, p.weights, g.c_sigma, g.c_omega_eps);
    CHECK(corrected == Approx(std::sqrt(p.weights.bound_factor() * bracket)).epsilon(1e-14));
    // The printed reading has the wrong units (Cω² vs Cω) and is off by a large factor.
    CHECK(std::abs(std::log(printed / corrected)) > std::log(4.0));
  }
}

TEST_CASE("Gains 1% above the Eq. (43) bounds: lambda_max(A) < 0 and the HJPDI < 0 at 10000 random states") {
  for (const auto& c : cases()) {
    INFO(c.name);
    const Mode mode = make(c.problem, gains_at(c.problem, 1.01));
    CHECK(mode.certificate().lambda_max < 0);
    CHECK(mode.schur_test().negative_definite());
    test::Random rng(43);
    int violations = 0;
    for (int i = 0; i < 10000; ++i) violations += mode.hjpdi(random_state(rng, c.velocity_scale, c.rate_scale)) >= 0;
    CHECK(violations == 0);
  }
}

TEST_CASE("Gains well below the Eq. (43) bounds: states where the HJPDI is >= 0 exist") {
  for (const auto& c : cases()) {
    INFO(c.name);
    const auto& p = c.problem;
    const auto good = gains_at(p, 1.5);
    // Cσ at half its bound: a pure velocity error.
    const Mode low_sigma = make(p, {0.5 * Mode::c_sigma_bound(p.body, p.weights), good.c_omega, good.c_omega_eps});
    CHECK(low_sigma.hjpdi(attitude_state(
              Deviation<double>{V3(c.velocity_scale, 0, 0), V3(V3::Zero()), identity_quaternion<double>()})) > 0);
    // Cωε at half its bound: a pure attitude error of 90° at rest.
    const Mode low_eps = make(p, {good.c_sigma, good.c_omega, 0.5 * Mode::c_omega_eps_bound(p.weights)});
    Quaternion<double> q;
    q << std::cos(pi / 4), std::sin(pi / 4), 0, 0;
    CHECK(low_eps.hjpdi(attitude_state(Deviation<double>{V3::Zero().eval(), V3::Zero().eval(), q})) > 0);
    CHECK(low_eps.certificate().lambda_max > 0);
  }
}

TEST_CASE("Eq. (44) holds automatically for gains satisfying Eqs. (41) and (43), so E > 0 (Sec. V claim)") {
  for (const auto& c : cases()) {
    INFO(c.name);
    test::Random rng(44);
    for (int k = 0; k < 200; ++k) {
      const double f = 1 + rng.log_uniform(-4, 1);
      const auto g = gains_at(c.problem, f);
      const Mode mode = make(c.problem, g);
      CHECK(mode.c_eta() > 0);
      CHECK(mode.lyapunov_positivity_margin() > 0);
      for (int i = 0; i < 20; ++i) CHECK(mode.lyapunov(random_state(rng, c.velocity_scale, c.rate_scale)) > 0);
    }
  }
}

TEST_CASE("Certificate covers (sigma, eps, omega) != 0: at eta = -1 (same attitude as identity) the HJPDI is 0") {
  // q and −q are the same attitude; E = 4Cη there and the state is a closed-loop equilibrium, so
  // the HJPDI cannot be strictly negative. Documented limit of the quaternion formulation.
  const Mode mode = make(f16_problem(), gains_at(f16_problem(), 1.1));
  const State x =
      attitude_state(Deviation<double>{V3::Zero().eval(), V3::Zero().eval(), Quaternion<double>(-1, 0, 0, 0)});
  CHECK(mode.hjpdi(x) == 0);
  CHECK(mode.control(x).isZero(0));
  CHECK(mode.lyapunov(x) == Approx(4 * mode.c_eta()).epsilon(1e-15));
}

TEST_CASE("Lemma 1 dissipation identity for the attitude mode") {
  for (const auto& c : cases()) {
    INFO(c.name);
    const Mode mode = make(c.problem, gains_at(c.problem, 1.2));
    const auto& w = c.problem.weights;
    test::Random rng(55);
    for (int i = 0; i < 500; ++i) {
      const State x = random_state(rng, c.velocity_scale, c.rate_scale);
      const auto identity = test::dissipation_identity(mode, x, test::disturbance_near_worst(mode, x, rng), w);
      CHECK(std::abs(identity.lhs - identity.rhs) <= 1e-12 * identity.scale);
      CHECK(identity.lhs < 0);
    }
  }
}

TEST_CASE("Mode 2 needs Omega0 = 0 and positive gains") {
  const auto p = f16_problem();
  CHECK(Mode::create(p.body, test::f16_trim(), p.weights, {1, 1, 1}).status() == Status::trim_body_rate_not_zero);
  CHECK(Mode::create(p.body, p.trim, p.weights, {1, 1, 0}).status() == Status::non_positive_gain);
  auto w = p.weights;
  w.rho_u = 3;
  CHECK(Mode::create(p.body, p.trim, w, {1, 1, 1}).status() == Status::gamma_not_above_rho_u);
}

TEMPLATE_TEST_CASE("Mode 2 in float and double: bounds certify", "", float, double) {
  using S = TestType;
  const auto body = test::f16<S>();
  const Trim<S> trim{Vector3<S>(S(500), S(20), S(2)), Vector3<S>::Zero()};
  const auto n = Normalization<S>::create(body, S(500)).value();
  const auto w = test::paper_weights<S>();
  const auto nb = n.normalize(body);
  const auto nt = n.normalize(trim);
  const S cs = S(1.01) * VelocityAttitudeMode<S>::c_sigma_bound(nb, w);
  const S ce = S(1.01) * VelocityAttitudeMode<S>::c_omega_eps_bound(w);
  const S cw = S(1.01) * VelocityAttitudeMode<S>::c_omega_bound(nb, nt, w, cs, ce);
  const auto mode = VelocityAttitudeMode<S>::create(nb, nt, w, {cs, cw, ce}).value();
  CHECK(mode.certificate().lambda_max < S(0));
  const auto q = quaternion_from_euler(Euler321<S>{S(0.5), S(0.2), S(-0.4)});
  const auto x =
      attitude_state(Deviation<S>{Vector3<S>(S(0.1), S(0), S(-0.05)), Vector3<S>(S(0.01), S(0.02), S(0)), q});
  CHECK(mode.hjpdi(x) < S(0));
}
