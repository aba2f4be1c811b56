// Mode 3, hovering (Sec. VI): attitude loop Eqs. (46)-(49), velocity loop Eqs. (50)-(53),
// their decoupling, with ERRATA 4 and 5.
#include <catch2/catch.hpp>

#include "nlhinf/control/hover.hpp"
#include "nlhinf/control/velocity_attitude.hpp"
#include "support/lemma1.hpp"
#include "support/test_support.hpp"

using namespace nlhinf;
using V3 = Vector3<double>;
using Attitude = HoverAttitudeLoop<double>;
using Velocity = HoverVelocityLoop<double>;

namespace {
constexpr double pi = 3.14159265358979323846;

struct Case {
  const char* name;
  MassPropertiesd body;
  double velocity_scale, rate_scale;
};
// The Lynx of Fig. 7, physical and normalized with the rotor tip speed as reference (715 ft/s,
// an assumed value: normalization does not change the sign of any certificate).
std::vector<Case> cases() {
  const auto lynx = test::lynx();
  const auto n = Normalizationd::create(lynx, 715.0).value();
  return {{"Lynx physical", lynx, 100, 3}, {"Lynx normalized", n.normalize(lynx), 0.2, 3 / n.rate()}};
}

ControlGains<double> gains_at(const MassPropertiesd& body, const DesignWeightsd& w, double factor) {
  const double ce = factor * Attitude::c_omega_eps_bound(w);
  return {factor * Velocity::c_sigma_bound(body, w), factor * Attitude::c_omega_bound(body, w, ce), ce};
}

Attitude::State random_attitude_state(test::Random& rng, double rate_scale) {
  const V3 w = rng.uniform() < 0.15 ? V3::Zero() : V3(rng.vector3<double>(1) * rate_scale * rng.log_uniform(-4, 0));
  Quaternion<double> q = rng.quaternion<double>();
  if (rng.uniform() < 0.15) q = identity_quaternion<double>();
  auto x = Attitude::make_state(q, w);
  if (x.isApprox(Attitude::make_state(identity_quaternion<double>(), V3::Zero()), 0)) x(4) = rate_scale;
  return x;
}
V3 random_velocity(test::Random& rng, double scale) { return rng.vector3<double>(1) * scale * rng.log_uniform(-4, 0); }
}  // namespace

TEST_CASE("Eqs. (47), (51): Lyapunov gradients match central differences, Eqs. (48), (52) are Eq. (6)") {
  const auto body = test::lynx();
  auto w = test::paper_weights();
  w.rho_u = 0.6;
  const auto g = gains_at(body, w, 1.2);
  const Attitude att = Attitude::create(body, w, g).value();
  const Velocity vel = Velocity::create(body, w, g).value();
  test::Random rng(47);
  for (int i = 0; i < 200; ++i) {
    const auto x = random_attitude_state(rng, 3);
    const auto fd = test::central_gradient([&](const Attitude::State& y) { return att.lyapunov(y); }, x, 1e-4);
    CHECK((fd - att.lyapunov_gradient(x)).norm() <= 1e-7 * (att.lyapunov_gradient(x).norm() + att.lyapunov(x)));
    CHECK(test::relative_error(att.control(x), Attitude::Control(-att.input_matrix().transpose() *
                                                                 att.lyapunov_gradient(x) / 0.36)) < 1e-14);
    const V3 s = random_velocity(rng, 100);
    const V3 fds = test::central_gradient([&](const V3& y) { return vel.lyapunov(y); }, s, 1e-3);
    CHECK(test::relative_error(fds, vel.lyapunov_gradient(s)) < 1e-7);
    CHECK(test::relative_error(vel.control(s), V3(-vel.input_matrix().transpose() * vel.lyapunov_gradient(s) / 0.36)) <
          1e-14);
  }
}

TEST_CASE("Sec. VI decoupling: both hover loops equal the velocity + attitude mode with Sigma0 = 0") {
  // "the attitude control u_ω in Eq. (48) and the velocity control u_σ in Eq. (52) are identical
  // to those obtained by letting Σ0 = 0 in Eq. (45)" — and so are E, the HJPDI and Eq. (42).
  for (const auto& c : cases()) {
    INFO(c.name);
    const auto w = test::paper_weights();
    const auto g = gains_at(c.body, w, 1.1);
    const auto hover = HoverModed::create(c.body, Trimd{}, w, g).value();
    const auto full = VelocityAttitudeModed::create(c.body, Trim<double>{}, w, g).value();
    // Same entries up to the grouping of the arithmetic.
    CHECK((hover.certificate_matrix() - full.certificate_matrix()).norm() <= 1e-15 * full.certificate_matrix().norm());
    CHECK(hover.certificate().lambda_max == Approx(full.certificate().lambda_max).epsilon(1e-14));
    test::Random rng(48);
    for (int i = 0; i < 500; ++i) {
      const auto xa = random_attitude_state(rng, c.rate_scale);
      const auto x = attitude_state(Deviation<double>{random_velocity(rng, c.velocity_scale), V3(xa.tail<3>()),
                                                      Quaternion<double>(xa(3), xa(0), xa(1), xa(2))});
      CHECK(test::relative_error(hover.control(x), full.control(x), 1e-300) < 1e-14);
      CHECK(test::relative_error(hover.lyapunov_gradient(x), full.lyapunov_gradient(x), 1e-300) < 1e-14);
      CHECK(test::relative_error(hover.drift(x), full.drift(x), 1e-300) < 1e-14);
      CHECK((hover.input_matrix() - full.input_matrix()).norm() == 0);
      const Vector6<double> u = hover.control(x), d = rng.vector<double, 6>(1) * (u.norm() + 1);
      CHECK(test::relative_error(hover.dynamics(x, u, d), full.dynamics(x, u, d), 1e-300) < 1e-13);
      CHECK(hover.performance(x).squared() == Approx(full.performance(x).squared()).epsilon(1e-14));
      CHECK(hover.lyapunov(x) == Approx(full.lyapunov(x)).epsilon(1e-13));
      const double scale = full.certificate_matrix().cwiseAbs().maxCoeff() * (x.squaredNorm() + 1);
      CHECK(std::abs(hover.hjpdi(x) - full.hjpdi(x)) <= 1e-12 * scale);
    }
  }
}

TEST_CASE("Velocity loop: the S(omega) sigma coupling vanishes from the HJPDI, which equals sigma^T M sigma") {
  const auto body = test::lynx();
  const auto w = test::paper_weights();
  const Velocity vel = Velocity::create(body, w, gains_at(body, w, 0.9)).value();
  const Matrix3<double> m = vel.certificate_matrix();
  test::Random rng(50);
  for (int i = 0; i < 1000; ++i) {
    const V3 s = random_velocity(rng, 100), omega = rng.vector3<double>(5);
    const double reference = s.dot(m * s);
    CHECK(vel.hjpdi(s, omega) == Approx(reference).epsilon(1e-12).margin(1e-300));
    CHECK(vel.hjpdi(s, omega) == Approx(vel.hjpdi(s, V3::Zero())).epsilon(1e-12).margin(1e-300));
  }
}

TEST_CASE("Closed velocity loop: d|sigma|^2/dt = -2 C_sigma/(rho_u^2 m) |sigma|^2 whatever the body rate") {
  // With u_σ of Eq. (52) and d = 0, σᵀ dσ/dt = σᵀ(−S(ω)σ − Cσσ/(ρu² m)): the exact exponential
  // decay of |σ| that Fig. 7 shows, independent of the (uncontrolled) attitude motion.
  const auto body = test::lynx();
  auto w = test::paper_weights();
  w.rho_u = 1.3;
  w.gamma = 2.6;
  const Velocity vel = Velocity::create(body, w, gains_at(body, w, 1.1)).value();
  test::Random rng(52);
  for (int i = 0; i < 500; ++i) {
    const V3 s = random_velocity(rng, 100), omega = rng.vector3<double>(5);
    const V3 ds = vel.drift(s, omega) + vel.input_matrix() * vel.control(s);
    const double rate = -vel.gains().c_sigma / (w.rho_u * w.rho_u * body.mass());
    CHECK(s.dot(ds) == Approx(rate * s.squaredNorm()).epsilon(1e-12));
  }
}

TEST_CASE(
    "Eq. (49) corrected is the exact threshold of the attitude certificate, as printed it is ~100x too large (ERRATA "
    "4)") {
  for (const auto& c : cases()) {
    INFO(c.name);
    const auto w = test::paper_weights();
    const double ce = 1.2 * Attitude::c_omega_eps_bound(w);
    const double bound = Attitude::c_omega_bound(c.body, w, ce);
    CHECK(Attitude::create(c.body, w, {1, bound * (1 + 1e-7), ce}).value().certificate().lambda_max < 0);
    CHECK(Attitude::create(c.body, w, {1, bound * (1 - 1e-7), ce}).value().certificate().lambda_max > 0);
    // Printed: sqrt(γ²ρu²(3Cωε + ρω/2)/(γ² − ρu²)) ‖I_M‖, i.e. the corrected bound × sqrt(‖I_M‖).
    const double printed = std::sqrt(w.bound_factor() * (3 * ce + w.rho_omega / 2)) * c.body.inertia_norm();
    CHECK(printed / bound == Approx(std::sqrt(c.body.inertia_norm())).epsilon(1e-12));
  }
  // For the physical Lynx that factor is sqrt(10 256) ≈ 101.
  CHECK(std::sqrt(test::lynx().inertia_norm()) == Approx(101.27).epsilon(1e-4));
}

TEST_CASE("ERRATA 5: Eq. (50b) needs the square root, without it the hover HJPDI fails above the bound") {
  // With h1 = ½ρσ m σᵀσ (no root), ½h1ᵀh1 is quartic in σ and outgrows the quadratic negative
  // terms: gains above Eq. (53) then violate the HJPDI at large σ.
  const auto body = test::lynx();
  const auto w = test::paper_weights();
  const Velocity vel = Velocity::create(body, w, gains_at(body, w, 1.5)).value();
  const V3 s(100, 0, 0);
  const double h_root = vel.performance(s).h1();
  CHECK(h_root * h_root == Approx(0.5 * w.rho_sigma * body.mass() * s.squaredNorm()).epsilon(1e-14));
  CHECK(vel.hjpdi(s, V3::Zero()) < 0);
  const double h_printed = 0.5 * w.rho_sigma * body.mass() * s.squaredNorm();
  const double lhs_printed = vel.hjpdi(s, V3::Zero()) - 0.5 * h_root * h_root + 0.5 * h_printed * h_printed;
  CHECK(lhs_printed > 0);
}

TEST_CASE("Gains 1% above Eqs. (49), (53): every hover certificate < 0 and the HJPDI < 0 at 10000 random states") {
  for (const auto& c : cases()) {
    INFO(c.name);
    const auto w = test::paper_weights();
    const auto g = gains_at(c.body, w, 1.01);
    const Attitude att = Attitude::create(c.body, w, g).value();
    const Velocity vel = Velocity::create(c.body, w, g).value();
    const HoverModed hover = HoverModed::create(c.body, Trimd{}, w, g).value();
    CHECK(att.certificate().lambda_max < 0);
    CHECK(vel.certificate().lambda_max < 0);
    CHECK(hover.certificate().lambda_max < 0);
    CHECK(att.schur_test().negative_definite());
    test::Random rng(53);
    int violations = 0;
    for (int i = 0; i < 10000; ++i) {
      const auto xa = random_attitude_state(rng, c.rate_scale);
      const V3 s = random_velocity(rng, c.velocity_scale), omega = rng.vector3<double>(3);
      violations += att.hjpdi(xa) >= 0;
      violations += vel.hjpdi(s, omega) >= 0;
      violations += hover.hjpdi(attitude_state(
                        Deviation<double>{s, V3(xa.tail<3>()), Quaternion<double>(xa(3), xa(0), xa(1), xa(2))})) >= 0;
    }
    CHECK(violations == 0);
  }
}

TEST_CASE("Hover gains well below the bounds: states where the HJPDI is >= 0 exist") {
  for (const auto& c : cases()) {
    INFO(c.name);
    const auto w = test::paper_weights();
    const auto good = gains_at(c.body, w, 1.5);
    const Velocity vel = Velocity::create(c.body, w, {0.5 * good.c_sigma / 1.5, 1, 1}).value();
    CHECK(vel.hjpdi(V3(1, 2, 3), V3::Zero()) > 0);
    const Attitude low_eps =
        Attitude::create(c.body, w, {1, good.c_omega, 0.5 * Attitude::c_omega_eps_bound(w)}).value();
    Quaternion<double> q;
    q << std::cos(pi / 4), 0, std::sin(pi / 4), 0;
    CHECK(low_eps.hjpdi(Attitude::make_state(q, V3::Zero())) > 0);
    const Attitude low_omega = Attitude::create(c.body, w, {1, 0.5 * good.c_omega / 1.5, good.c_omega_eps}).value();
    CHECK(low_omega.certificate().lambda_max > 0);
  }
}

TEST_CASE("Lemma 1 dissipation identity for the full hover mode (both loops)") {
  for (const auto& c : cases()) {
    INFO(c.name);
    const auto w = test::paper_weights();
    const HoverModed mode = HoverModed::create(c.body, Trimd{}, w, gains_at(c.body, w, 1.2)).value();
    test::Random rng(56);
    for (int i = 0; i < 500; ++i) {
      const auto xa = random_attitude_state(rng, c.rate_scale);
      const auto x = attitude_state(Deviation<double>{random_velocity(rng, c.velocity_scale), V3(xa.tail<3>()),
                                                      Quaternion<double>(xa(3), xa(0), xa(1), xa(2))});
      const auto identity = test::dissipation_identity(mode, x, test::disturbance_near_worst(mode, x, rng), w);
      CHECK(std::abs(identity.lhs - identity.rhs) <= 1e-12 * identity.scale);
      CHECK(identity.lhs < 0);
    }
  }
}

TEST_CASE("Hover loops refuse non-positive gains and gamma <= rho_u") {
  const auto body = test::lynx();
  auto w = test::paper_weights();
  CHECK(Attitude::create(body, w, {0, 1, 1}).ok());  // Cσ is not the attitude loop's gain
  CHECK(Attitude::create(body, w, {1, 0, 1}).status() == Status::non_positive_gain);
  CHECK(Attitude::create(body, w, {1, 1, -1}).status() == Status::non_positive_gain);
  CHECK(Velocity::create(body, w, {0, 0, 0}).status() == Status::non_positive_gain);
  CHECK(Velocity::create(body, w, {1, 0, 0}).ok());
  CHECK(HoverModed::create(body, Trimd{}, w, {1, 1, 0}).status() == Status::non_positive_gain);
  w.gamma = 0.9;
  CHECK(HoverModed::create(body, Trimd{}, w, {1, 1, 1}).status() == Status::gamma_not_above_rho_u);
}
