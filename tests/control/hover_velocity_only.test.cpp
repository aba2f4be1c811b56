// HoverVelocityOnlyMode (control/hover_velocity_only.hpp): the hover velocity loop of Sec. VI.B
// closed, the attitude loop open (the paper's Fig. 7), on the full state x = [σ; ε; η; ω].
#include <catch2/catch.hpp>

#include <cmath>

#include "nlhinf/control/hover.hpp"
#include "nlhinf/control/hover_velocity_only.hpp"
#include "support/lemma1.hpp"
#include "support/test_support.hpp"

using namespace nlhinf;
using V3 = Vector3<double>;
using Mode = HoverVelocityOnlyModed;
using State = Mode::State;

namespace {
struct Case {
  const char* name;
  MassPropertiesd body;
  double velocity_scale, rate_scale;
};
std::vector<Case> cases() {
  const auto lynx = test::lynx();
  const auto n = Normalizationd::create(lynx, 715.0).value();
  return {{"Lynx physical", lynx, 100, 3}, {"Lynx normalized", n.normalize(lynx), 0.2, 3 / n.rate()}};
}

DesignWeightsd weights() {
  auto w = test::paper_weights();
  w.rho_u = 0.8;  // non-unit ρu and ρσ, so that a missing factor shows
  w.rho_sigma = 1.7;
  return w;
}

State random_state(test::Random& rng, double velocity_scale, double rate_scale) {
  Deviationd d;
  d.sigma = rng.uniform() < 0.1 ? V3(V3::Zero()) : V3(rng.vector3<double>(1) * velocity_scale * rng.log_uniform(-4, 0));
  d.omega = rng.uniform() < 0.1 ? V3(V3::Zero()) : V3(rng.vector3<double>(1) * rate_scale * rng.log_uniform(-4, 0));
  d.attitude = rng.quaternion<double>();
  return Mode::state(d);
}
}  // namespace

TEST_CASE(
    "HoverVelocityOnlyMode equals the hover velocity loop on sigma: control (Eq. 52, no moment), E of Eq. (51), HJPDI, "
    "A11") {
  for (const auto& c : cases()) {
    INFO(c.name);
    const auto w = weights();
    const double cs = 1.3 * HoverVelocityLoopd::c_sigma_bound(c.body, w);
    const ControlGainsd g{cs, 0, 0};  // Cω, Cωε are not read: zero is accepted
    const Mode mode = Mode::create(c.body, Trimd{}, w, g).value();
    const HoverVelocityLoopd loop = HoverVelocityLoopd::create(c.body, w, g).value();
    const double m = c.body.mass(), k = 1 / (w.rho_u * w.rho_u), kappa = w.hjpdi_coefficient();
    // A11 of Eq. (42): [½(γ⁻² − ρu⁻²)Cσ² + ¼ m_s ρσ] I3.
    const double a11 = 0.5 * kappa * cs * cs + 0.25 * m * w.rho_sigma;
    CHECK(mode.certificate_matrix() == loop.certificate_matrix());
    CHECK((mode.certificate_matrix() - a11 * Matrix3<double>::Identity()).norm() <= 1e-15 * std::abs(a11) * 3);
    CHECK(mode.certificate().lambda_max == Approx(a11).epsilon(1e-15));
    const auto groups = mode.certificate_groups();
    REQUIRE(groups.count == 1);
    CHECK(groups.value[0] == Approx(a11).epsilon(1e-15));
    CHECK(groups.gradient[0][0] == Approx(kappa * cs).epsilon(1e-15));  // ∂a11/∂Cσ
    CHECK(groups.gradient[0][1] == 0);
    CHECK(groups.gradient[0][2] == 0);
    test::Random rng(52);
    for (int i = 0; i < 500; ++i) {
      const State x = random_state(rng, c.velocity_scale, c.rate_scale);
      const V3 s = x.head<3>(), omega = x.tail<3>();
      // Eq. (52) and no moment command, written out.
      const Vector6<double> u = mode.control(x);
      CHECK(V3(u.head<3>()) == loop.control(s));
      CHECK(test::relative_error(V3(u.head<3>()), V3(-k * cs * s), 1e-300) <= 1e-15);
      CHECK(u.tail<3>() == V3::Zero());
      // Eq. (51): E = ½ Cσ m_s σᵀσ, nothing of the attitude.
      CHECK(mode.lyapunov(x) == loop.lyapunov(s));
      CHECK(mode.lyapunov(x) == Approx(0.5 * cs * m * s.squaredNorm()).epsilon(1e-15).margin(1e-300));
      CHECK(mode.lyapunov_gradient(x).tail<7>().isZero(0));
      // Eq. (50b) corrected (ERRATA 5): h1² = ½ ρσ m_s σᵀσ, no attitude part.
      CHECK(mode.performance(x).squared() ==
            Approx(0.5 * w.rho_sigma * m * s.squaredNorm()).epsilon(1e-15).margin(1e-300));
      CHECK(mode.performance(x).attitude == 0);
      // The HJPDI (Eq. 5 on the full state) is the velocity loop's, = σᵀ A11 σ whatever ω and q.
      CHECK(mode.hjpdi(x) == loop.hjpdi(s, omega));
      CHECK(mode.hjpdi(x) == Approx(a11 * s.squaredNorm()).epsilon(1e-12).margin(1e-300));
      CHECK(Mode::certificate_coordinates(x) == s);
    }
  }
}

TEST_CASE("HoverVelocityOnlyMode: its velocity loop is HoverMode's, its attitude loop is open") {
  const auto body = test::lynx();
  const auto w = weights();
  const auto g = scaled_gain_bounds<HoverModed>(body, Trimd{}, w, 1.2);
  const HoverModed hover = HoverModed::create(body, Trimd{}, w, g).value();
  const Mode alone = Mode::create(body, Trimd{}, w, g).value();
  test::Random rng(7);
  for (int i = 0; i < 200; ++i) {
    const State x = random_state(rng, 100, 3);
    CHECK(alone.control(x).head<3>() == hover.control(x).head<3>());
    CHECK(alone.drift(x) == hover.drift(x));  // same vehicle, same Eq. (14) and (34)
    CHECK(alone.input_matrix() == hover.input_matrix());
    CHECK(alone.performance(x).kinetic == hover.velocity_loop().performance(V3(x.head<3>())).kinetic);
  }
  CHECK(alone.certificate().lambda_max == hover.velocity_loop().certificate().lambda_max);
  CHECK(Mode::gain_bounds(body, Trimd{}, w, g).c_sigma == HoverVelocityLoopd::c_sigma_bound(body, w));
  CHECK(Mode::gain_bounds(body, Trimd{}, w, g).c_omega == 0);
  CHECK(Mode::gain_bounds(body, Trimd{}, w, g).c_omega_eps == 0);
}

TEST_CASE(
    "HoverVelocityOnlyMode: its drift is the torque-free rigid body, kinetic energy and angular momentum conserved") {
  // Hover: Ω0 = 0, so Ω = ω and Eq. (14b) is Euler's torque-free equation I_M dω/dt = −ω × I_M ω:
  // d(½ωᵀI_Mω)/dt = ωᵀ I_M dω/dt = 0 and d(½|I_Mω|²)/dt = (I_Mω)ᵀ I_M dω/dt = 0. The attitude
  // (Eq. 34) keeps |q| and the velocity error turns without changing length (σᵀ dσ/dt = −σᵀ(ω × σ)
  // = 0). With the loop closed (u_ω = 0) the rotation stays free while |σ| decays as
  // d|σ|²/dt = −2 Cσ/(ρu² m_s) |σ|².
  for (const auto& c : cases()) {
    INFO(c.name);
    const auto w = weights();
    const double cs = 1.1 * HoverVelocityLoopd::c_sigma_bound(c.body, w);
    const Mode mode = Mode::create(c.body, Trimd{}, w, ControlGainsd{cs, 0, 0}).value();
    const Matrix3<double>& im = c.body.inertia();
    test::Random rng(12);
    for (int i = 0; i < 1000; ++i) {
      const State x = random_state(rng, c.velocity_scale, c.rate_scale);
      const Deviationd d = Mode::deviation(x);
      for (const bool closed : {false, true}) {
        const State dx = closed ? mode.dynamics(x, mode.control(x), Vector6<double>::Zero()) : mode.drift(x);
        const Deviationd r = Mode::deviation(dx);
        const V3 h = im * d.omega;
        // Each product rounds to ε of |ω| |I_M ω|² or so; 1e-12 of it catches any missing term.
        const double scale = h.norm() * d.omega.norm() + 1e-300;
        CHECK(std::abs(d.omega.dot(im * r.omega)) <= 1e-12 * scale);            // d(½ωᵀI_Mω)/dt = 0
        CHECK(std::abs(h.dot(im * r.omega)) <= 1e-12 * scale * h.norm());       // d(½|I_Mω|²)/dt = 0
        CHECK(std::abs(d.attitude.dot(r.attitude)) <= 1e-15 * d.omega.norm());  // d|q|²/dt = 0
        const double expected = closed ? -cs / (w.rho_u * w.rho_u * c.body.mass()) * d.sigma.squaredNorm() : 0.0;
        CHECK(std::abs(d.sigma.dot(r.sigma) - expected) <=
              1e-12 * d.sigma.squaredNorm() * (d.omega.norm() + cs / c.body.mass()) + 1e-300);
      }
    }
  }
}

TEST_CASE("HoverVelocityOnlyMode: Lemma 1 dissipation identity on the full state") {
  for (const auto& c : cases()) {
    INFO(c.name);
    const auto w = weights();
    const Mode mode =
        Mode::create(c.body, Trimd{}, w, ControlGainsd{1.2 * HoverVelocityLoopd::c_sigma_bound(c.body, w), 0, 0})
            .value();
    test::Random rng(51);
    for (int i = 0; i < 500; ++i) {
      const State x = random_state(rng, c.velocity_scale, c.rate_scale);
      const auto identity = test::dissipation_identity(mode, x, test::disturbance_near_worst(mode, x, rng), w);
      CHECK(std::abs(identity.lhs - identity.rhs) <= 1e-12 * identity.scale);
      if (!x.head<3>().isZero(0)) CHECK(identity.lhs < 0);
    }
  }
}
