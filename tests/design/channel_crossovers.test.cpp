// design/channel_crossovers.hpp: the exact gain crossovers of a channel against closed forms (a PD
// loop on a double integrator, a loop crossing over three times), against the frequency grid of
// analysis::channel_margins on the vehicles' loops (ideal, first- and second-order actuators,
// gains over six decades), and its refusal of a candidate that is no crossover.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>

#include <nlhinf/design/channel_crossovers.hpp>
#include <nlhinf/design/implementation_limits.hpp>

#include "design_fixtures.hpp"

using namespace nlhinf;
using Catch::Matchers::WithinRel;
using design_test::trim_of;

namespace {

constexpr double kPi = 3.141592653589793;

/// A loop of `n` states with every matrix zero.
analysis::LinearLoop<double> empty_loop(int n) {
  analysis::LinearLoop<double> loop;
  loop.a.setZero(n, n);
  loop.b.setZero(n, 6);
  loop.k.setZero(6, n);
  return loop;
}

/// Channel 0 a double integrator ẍ = v under u = −kp x − kd ẋ; the other channels stable first-order
/// lags of their own (ẏ = −y + v_c, u_c = −y): L_0 = (kd s + kp)/s².
analysis::LinearLoop<double> pd_loop(double kp, double kd) {
  analysis::LinearLoop<double> loop = empty_loop(7);
  loop.a(0, 1) = 1;
  loop.b(1, 0) = 1;
  loop.k(0, 0) = -kp;
  loop.k(0, 1) = -kd;
  for (int c = 1; c < 6; ++c) {
    loop.a(1 + c, 1 + c) = -1;
    loop.b(1 + c, c) = 1;
    loop.k(c, 1 + c) = -1;
  }
  return loop;
}

}  // namespace

TEST_CASE("channel crossovers: a PD loop on a double integrator crosses over where w^4 = kd^2 w^2 + kp^2") {
  for (const auto& [kp, kd] : {std::pair{1.0, 1.0}, {4.0, 0.5}, {1e6, 3e2}, {1e-4, 2e-2}}) {
    const ChannelCrossovers c = channel_crossovers(pd_loop(kp, kd), 0);
    REQUIRE(c.evaluated);
    CHECK(c.count == 1);
    const double w = std::sqrt(0.5 * (kd * kd + std::sqrt(kd * kd * kd * kd + 4 * kp * kp)));
    const double pm = std::atan2(kd * w, kp);  // ∠L = ∠(kp + j kd ω) − π
    CHECK_THAT(c.crossover_rad_s, WithinRel(w, 1e-12));
    CHECK_THAT(c.phase_margin_deg, WithinRel(pm * 180 / kPi, 1e-12));
    CHECK_THAT(c.delay_margin_s, WithinRel(pm / w, 1e-12));
    CHECK(c.delay_crossover_rad_s == c.crossover_rad_s);
  }
}

TEST_CASE("channel crossovers: three crossovers of a resonant loop, the margins from the worst of them") {
  // L(s) = 2 ω_r² / ((s + 1)(s² + 2ζω_r s + ω_r²)) · 25 … a lag whose resonance lifts |L| above 1
  // again: |L| crosses 1 three times. The reference crossovers are the roots of |L(jω)|² = 1 found
  // by bisection on a fine bracket, independently of the Hamiltonian.
  const double wr = 10, zeta = 0.02, gain = 2.0;
  analysis::LinearLoop<double> loop = empty_loop(8);
  // x0: ẋ0 = −x0 + v0; x1, x2: the resonance driven by x0; u0 = −gain ω_r² x1.
  loop.a(0, 0) = -1;
  loop.b(0, 0) = 1;
  loop.a(1, 2) = 1;
  loop.a(2, 1) = -wr * wr;
  loop.a(2, 2) = -2 * zeta * wr;
  loop.a(2, 0) = 1;
  loop.k(0, 1) = -gain * wr * wr;
  for (int c = 1; c < 6; ++c) {
    loop.a(2 + c, 2 + c) = -2;
    loop.b(2 + c, c) = 1;
    loop.k(c, 2 + c) = -1;
  }
  const auto l = [&](double w) {
    const std::complex<double> s(0, w);
    return gain * wr * wr / ((s + 1.0) * (s * s + 2 * zeta * wr * s + wr * wr));
  };
  double expected_pm = 1e300, expected_dm = 1e300, expected_wc = 0;
  int crossings = 0;
  double previous = 1e-3;
  for (double w = 1e-3 * 1.001; w < 1e3; w *= 1.001) {
    if ((std::abs(l(previous)) > 1) != (std::abs(l(w)) > 1)) {
      double lo = previous, hi = w;
      const bool above = std::abs(l(lo)) > 1;
      for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        ((std::abs(l(mid)) > 1) == above ? lo : hi) = mid;
      }
      ++crossings;
      const double pm = 180 + std::arg(l(lo)) * 180 / kPi;
      const double wrapped = pm - 360 * std::ceil((pm - 180) / 360);
      if (wrapped < expected_pm) expected_pm = wrapped, expected_wc = lo;
      double phase = kPi + std::arg(l(lo));
      phase = phase - 2 * kPi * std::ceil(phase / (2 * kPi)) + 2 * kPi;
      if (phase / lo < expected_dm) expected_dm = phase / lo;
    }
    previous = w;
  }
  REQUIRE(crossings == 3);
  const ChannelCrossovers c = channel_crossovers(loop, 0);
  REQUIRE(c.evaluated);
  CHECK(c.count == 3);
  CHECK_THAT(c.crossover_rad_s, WithinRel(expected_wc, 1e-12));
  CHECK_THAT(c.phase_margin_deg, WithinRel(expected_pm, 1e-11));
  CHECK_THAT(c.delay_margin_s, WithinRel(expected_dm, 1e-11));
}

TEST_CASE("channel crossovers: an uncontrollable undamped mode is no crossover, and L = 0 has none") {
  // Two identical undamped oscillators driven alike, read as their difference: L_0 ≡ 0 exactly in
  // exact arithmetic, but both are on the path from b to c, so H has ±5j, which must be refused.
  analysis::LinearLoop<double> loop = empty_loop(9);
  for (int o = 0; o < 2; ++o) {
    loop.a(2 * o, 2 * o + 1) = 1;
    loop.a(2 * o + 1, 2 * o) = -25;
    loop.b(2 * o + 1, 0) = 1;
  }
  loop.k(0, 0) = 1;
  loop.k(0, 2) = -1;
  for (int c = 1; c < 6; ++c) {
    loop.a(3 + c, 3 + c) = -1;
    loop.b(3 + c, c) = 1;
    loop.k(c, 3 + c) = -1;
  }
  const ChannelCrossovers c = channel_crossovers(loop, 0);
  REQUIRE(c.evaluated);
  CHECK(c.count == 0);
  CHECK(std::isinf(c.delay_margin_s));
  CHECK(std::isnan(c.crossover_rad_s));
  const ChannelCrossovers none = channel_crossovers(empty_loop(3), 2);
  CHECK(none.evaluated);
  CHECK(none.count == 0);
}

TEST_CASE("channel crossovers: a delayed or invalid loop is not evaluated (the grid applies)") {
  analysis::LinearLoop<double> loop = pd_loop(1, 1);
  loop.delay = 1e-3;
  CHECK_FALSE(channel_crossovers(loop, 0).evaluated);
  CHECK_FALSE(channel_crossovers(analysis::LinearLoop<double>{}, 0).evaluated);
  CHECK_FALSE(channel_crossovers(pd_loop(1, 1), 6).evaluated);
}

TEST_CASE("channel crossovers agree with the frequency grid of channel_margins on the vehicles' loops") {
  // F-16 modes 1 and 2 and the Lynx hover, physical units, gains from 1e-3 to 1e3 × the bounds
  // solution's, ideal, first-order (20 ms) and second-order (40 rad/s, ζ = 0.7) actuators. The grid
  // refines each crossover to 1e-10 in ω (300 points a decade): the two agree to 1e-8.
  struct Vehicle {
    ModeId mode;
    MassPropertiesd body;
    Trim<double> trim;
    double speed;
  };
  const Vehicle vehicles[] = {
      {design_test::velocity_body_rate(), design_test::f16_body(), trim_of(500, 20, 2, 0.1, 0.1, 0.1), 500},
      {design_test::velocity_attitude(), design_test::f16_body(), trim_of(500, 20, 2, 0, 0, 0), 500},
      {design_test::hover(), design_test::lynx_body(), trim_of(0, 0, 0, 0, 0, 0), 715}};
  int compared = 0;
  for (const Vehicle& v : vehicles) {
    const DesignProblem p = design_test::problem(v.mode, v.body, v.trim, v.speed);
    const auto n = Normalizationd::create(v.body, v.trim, v.speed).value();
    const ControlGains<double> bounds = scaled_bounds(p, 1.1);
    for (int actuators = 0; actuators < 3; ++actuators) {
      Plantd plant = Plantd::of(v.body);
      if (actuators == 1) plant.actuators.time_constant.setConstant(0.02);
      if (actuators == 2) {
        plant.actuators.natural_frequency.setConstant(40);
        plant.actuators.damping.setConstant(0.7);
      }
      const LoopModel model{v.mode, v.body, v.trim, p.weights, plant};
      for (double scale : {1e-3, 1e-1, 1.0, 1e1, 1e3}) {
        const ControlGains<double> g{bounds.c_sigma * scale, bounds.c_omega * scale, bounds.c_omega_eps * scale};
        const analysis::LinearLoop<double> loop =
            linear_loop(model, physical_gains(g, {n.gain_sigma(), n.gain_omega(), n.gain_omega_eps()}));
        REQUIRE(loop.valid());
        for (int ch = 0; ch < 6; ++ch) {
          INFO(v.mode.name() << " actuators " << actuators << " scale " << scale << " channel " << ch);
          const ChannelCrossovers exact = channel_crossovers(loop, ch);
          const analysis::LoopMargins<double> grid = analysis::channel_margins(loop, ch);
          REQUIRE(exact.evaluated);
          if (std::isinf(grid.delay_margin_s)) {
            CHECK(std::isinf(exact.delay_margin_s));
            continue;
          }
          CHECK_THAT(exact.delay_margin_s, WithinRel(grid.delay_margin_s, 1e-8));
          CHECK_THAT(exact.crossover_rad_s, WithinRel(grid.crossover_rad_s, 1e-8));
          CHECK_THAT(exact.phase_margin_deg, WithinRel(grid.phase_margin_deg, 1e-8));
          ++compared;
        }
      }
    }
  }
  CHECK(compared > 150);
}
