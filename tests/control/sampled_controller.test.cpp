// The sampled-data controller (control/sampled_controller.hpp): at a sample instant it is the
// mode's law (Eqs. 31, 45, 48, 52) on the deviations from trim, clamped per axis, with a status
// word; it never hands on a NaN.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "nlhinf/control/sampled_controller.hpp"
#include "support/test_support.hpp"

using namespace nlhinf;
using V3 = Vector3<double>;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const Trim<double> f16_level{V3(500, 20, 2), V3::Zero()};
const ControlGains<double> gains{3.0e3, 2.0e5, 4.0e5};  // physical, all > 0 (any positive gains do here)

Measurement<double> measured(const V3& velocity, const V3& rate, const Quaternion<double>& q) {
  Measurement<double> m;
  m.velocity = velocity;
  m.body_rate = rate;
  m.attitude = q;
  return m;
}

Quaternion<double> tilted() {  // 20° about an oblique axis, unit norm
  const V3 axis = V3(1, -2, 0.5).normalized();
  const double half = 10 * 3.14159265358979323846 / 180;
  return Quaternion<double>(std::cos(half), std::sin(half) * axis(0), std::sin(half) * axis(1),
                            std::sin(half) * axis(2));
}
}  // namespace

TEST_CASE(
    "sampled controller: the command at a sample instant is the mode's law on the measured deviations (Eqs. 31, 45, "
    "48, 52)") {
  const V3 velocity = f16_level.velocity + V3(12, -3, 4), rate(0.02, -0.05, 0.01);
  const Quaternion<double> q = tilted();

  SECTION("velocity + body rate, Eq. (31)") {
    const Trim<double> trim = test::f16_trim();
    const auto mode = VelocityBodyRateModed::create(test::f16(), trim, test::paper_weights(), gains);
    REQUIRE(mode.ok());
    auto c = SampledVelocityBodyRateControllerd::create(mode.value());
    REQUIRE(c.ok());
    const Vector6<double> x = (Vector6<double>() << velocity - trim.velocity, rate - trim.body_rate).finished();
    const Command<double> u = c.value().update(measured(velocity, rate, Quaternion<double>(kNaN, kNaN, kNaN, kNaN)));
    CHECK(u.stacked() == mode.value().control(x));  // same arithmetic: bitwise
    CHECK(u.status.clean());                        // q is not used by this mode, so not checked
  }
  SECTION("velocity + attitude, Eq. (45)") {
    const auto mode = VelocityAttitudeModed::create(test::f16(), f16_level, test::paper_weights(), gains);
    REQUIRE(mode.ok());
    auto c = SampledVelocityAttitudeControllerd::create(mode.value());
    REQUIRE(c.ok());
    const Command<double> u = c.value().update(measured(velocity, rate, q));
    CHECK(u.stacked() ==
          mode.value().control(attitude_state(Deviation<double>{V3(velocity - f16_level.velocity), rate, q})));
    CHECK(u.status.clean());
    CHECK(c.value().last().stacked() == u.stacked());
  }
  SECTION("hover, Eqs. (52) and (48)") {
    const auto mode = HoverModed::create(test::lynx(), Trimd{}, test::paper_weights(), gains);
    REQUIRE(mode.ok());
    auto c = SampledHoverControllerd::create(mode.value());
    REQUIRE(c.ok());
    const V3 hover_velocity(3, -1, 2);
    const Command<double> u = c.value().update(measured(hover_velocity, rate, q));
    CHECK(u.stacked() == mode.value().control(attitude_state(Deviation<double>{hover_velocity, rate, q})));
  }
  SECTION("hover velocity loop alone, Eq. (52), no moment") {
    const auto mode = HoverVelocityOnlyModed::create(test::lynx(), Trimd{}, test::paper_weights(), gains);
    REQUIRE(mode.ok());
    auto c = SampledHoverVelocityControllerd::create(mode.value());
    REQUIRE(c.ok());
    // The attitude is not read by this law: a NaN quaternion is neither checked nor rejected.
    const Command<double> u =
        c.value().update(measured(V3(3, -1, 2), rate, Quaternion<double>(kNaN, kNaN, kNaN, kNaN)));
    CHECK(u.force == mode.value().velocity_loop().control(V3(3, -1, 2)));
    CHECK(u.stacked() == mode.value().control(attitude_state(Deviation<double>{V3(3, -1, 2), rate, q})));
    CHECK(u.moment == V3::Zero());
    CHECK(u.status.clean());
  }
}

TEST_CASE("sampled controller: saturation clamps each axis exactly to its limit and sets that axis's bit") {
  const auto mode = VelocityAttitudeModed::create(test::f16(), f16_level, test::paper_weights(), gains);
  REQUIRE(mode.ok());
  const V3 velocity = f16_level.velocity + V3(12, -3, 4), rate(0.02, -0.05, 0.01);
  const Vector6<double> free =
      mode.value().control(attitude_state(Deviation<double>{V3(velocity - f16_level.velocity), rate, tilted()}));
  // Limits: X, M and N below |u| (clamped), Y, Z and L above (untouched); L unlimited.
  SaturationLimits<double> limits;
  limits.force = V3(0.5 * std::abs(free(0)), 2 * std::abs(free(1)), 2 * std::abs(free(2)));
  limits.moment = V3(kInf, 0.25 * std::abs(free(4)), 0.9 * std::abs(free(5)));
  auto c = SampledVelocityAttitudeControllerd::create(mode.value(), limits);
  REQUIRE(c.ok());
  const Command<double> u = c.value().update(measured(velocity, rate, tilted()));
  CHECK(u.force(0) == std::copysign(limits.force(0), free(0)));
  CHECK(u.force(1) == free(1));
  CHECK(u.force(2) == free(2));
  CHECK(u.moment(0) == free(3));
  CHECK(u.moment(1) == std::copysign(limits.moment(1), free(4)));
  CHECK(u.moment(2) == std::copysign(limits.moment(2), free(5)));
  CHECK(u.status.bits == (ControllerStatus::saturated_force_x | ControllerStatus::saturated_moment_m |
                          ControllerStatus::saturated_moment_n));
  CHECK(u.status.saturated(0));
  CHECK_FALSE(u.status.saturated(1));
  CHECK(u.status.any_saturated());
  CHECK_FALSE(u.status.rejected());

  // The opposite sign clamps to −limit.
  const Command<double> v =
      c.value().update(measured(V3(2 * f16_level.velocity - velocity), -rate,
                                Quaternion<double>(tilted()(0), -tilted()(1), -tilted()(2), -tilted()(3))));
  CHECK(v.force(0) == -std::copysign(limits.force(0), free(0)));
  CHECK(v.status.bits == u.status.bits);
}

TEST_CASE(
    "sampled controller: a NaN or infinite measurement is rejected, the previous command held, nothing non-finite "
    "comes out") {
  const auto mode = VelocityAttitudeModed::create(test::f16(), f16_level, test::paper_weights(), gains);
  REQUIRE(mode.ok());
  auto c = SampledVelocityAttitudeControllerd::create(mode.value());
  REQUIRE(c.ok());
  const V3 velocity = f16_level.velocity + V3(12, -3, 4), rate(0.02, -0.05, 0.01);

  // Before any accepted sample: zero.
  const Command<double> first = c.value().update(measured(V3(kNaN, 0, 0), rate, tilted()));
  CHECK(first.status.bits == ControllerStatus::input_rejected);
  CHECK(first.stacked() == Vector6<double>::Zero());
  CHECK(c.value().consecutive_rejections() == 1);

  const Command<double> good = c.value().update(measured(velocity, rate, tilted()));
  CHECK(good.status.clean());
  CHECK(c.value().consecutive_rejections() == 0);
  REQUIRE(good.stacked().allFinite());

  const Measurement<double> bad[] = {
      measured(velocity, V3(0, kInf, 0), tilted()), measured(velocity, rate, Quaternion<double>(kNaN, 0, 0, 0)),
      measured(velocity, rate, Quaternion<double>::Zero()),  // zero norm: no attitude
      measured(V3(1e308, 1e308, 1e308), rate, tilted()),     // finite, but the law overflows
  };
  std::uint32_t n = 0;
  for (const Measurement<double>& m : bad) {
    const Command<double> u = c.value().update(m);
    CHECK(u.status.bits == ControllerStatus::input_rejected);
    CHECK(u.stacked() == good.stacked());
    CHECK(u.stacked().allFinite());
    CHECK(c.value().consecutive_rejections() == ++n);
  }
  c.value().reset();
  CHECK(c.value().last().stacked() == Vector6<double>::Zero());
  CHECK(c.value().consecutive_rejections() == 0);
}

TEST_CASE("sampled controller: a quaternion off unit norm is rescaled before use and flagged") {
  const auto mode = VelocityAttitudeModed::create(test::f16(), f16_level, test::paper_weights(), gains);
  REQUIRE(mode.ok());
  auto c = SampledVelocityAttitudeControllerd::create(mode.value());
  REQUIRE(c.ok());
  const V3 velocity = f16_level.velocity, rate(0.02, -0.05, 0.01);
  const Command<double> unit = c.value().update(measured(velocity, rate, tilted()));
  const Command<double> scaled = c.value().update(measured(velocity, rate, Quaternion<double>(1.1 * tilted())));
  CHECK(unit.status.clean());
  CHECK(scaled.status.bits == ControllerStatus::attitude_renormalized);
  // Rescaling by 1/‖q‖ recovers the unit quaternion to rounding (a few ulps of the moment).
  for (int i = 0; i < 3; ++i) CHECK_THAT(scaled.moment(i), Catch::Matchers::WithinRel(unit.moment(i), 1e-13));
  // Within √ε of unit norm: used as given, no flag.
  const Command<double> near = c.value().update(measured(velocity, rate, Quaternion<double>((1 + 1e-10) * tilted())));
  CHECK(near.status.clean());
}

TEST_CASE("sampled controller: create refuses non-positive or NaN limits and accepts infinity") {
  const auto mode = VelocityBodyRateModed::create(test::f16(), test::f16_trim(), test::paper_weights(), gains);
  REQUIRE(mode.ok());
  SaturationLimits<double> l;
  CHECK(l.is_unlimited());
  CHECK(SampledVelocityBodyRateControllerd::create(mode.value(), l).ok());
  l.force(1) = 0;
  CHECK(SampledVelocityBodyRateControllerd::create(mode.value(), l).status() == Status::non_positive_limit);
  l.force(1) = -5;
  CHECK(SampledVelocityBodyRateControllerd::create(mode.value(), l).status() == Status::non_positive_limit);
  l.force(1) = 5;
  CHECK_FALSE(l.is_unlimited());
  CHECK(SampledVelocityBodyRateControllerd::create(mode.value(), l).ok());
  l.moment(2) = kNaN;
  CHECK(SampledVelocityBodyRateControllerd::create(mode.value(), l).status() == Status::non_finite_input);
  l.moment(2) = -kInf;
  CHECK(SampledVelocityBodyRateControllerd::create(mode.value(), l).status() == Status::non_finite_input);
}

TEST_CASE("sampled controller: float instantiation gives the double command to float rounding") {
  const auto md = VelocityAttitudeModed::create(test::f16(), f16_level, test::paper_weights(), gains);
  const auto mf = VelocityAttitudeModef::create(
      test::f16<float>(), Trim<float>{f16_level.velocity.cast<float>(), Vector3<float>::Zero()},
      test::paper_weights<float>(),
      ControlGains<float>{float(gains.c_sigma), float(gains.c_omega), float(gains.c_omega_eps)});
  REQUIRE(md.ok());
  REQUIRE(mf.ok());
  auto cd = SampledVelocityAttitudeControllerd::create(md.value());
  auto cf = SampledVelocityAttitudeControllerf::create(mf.value(), SaturationLimits<float>{});
  REQUIRE(cf.ok());
  const V3 velocity = f16_level.velocity + V3(12, -3, 4), rate(0.02, -0.05, 0.01);
  const Command<double> ud = cd.value().update(measured(velocity, rate, tilted()));
  Measurement<float> m;
  m.velocity = velocity.cast<float>();
  m.body_rate = rate.cast<float>();
  m.attitude = tilted().cast<float>();
  const Command<float> uf = cf.value().update(m);
  CHECK(uf.status.clean());
  // σ = Σ − Σ0 loses float's 24 bits of |Σ0| = 500: about 3e-5 ft/s of 12, so ~1e-5 relative.
  for (int i = 0; i < 6; ++i) CHECK_THAT(double(uf.stacked()(i)), Catch::Matchers::WithinRel(ud.stacked()(i), 1e-4));
}

TEMPLATE_TEST_CASE(
    "sampled controller: for every registered mode the command is control(state(measured deviation)), q read iff the "
    "law reads it",
    "", VelocityBodyRateModed, VelocityAttitudeModed, HoverModed, HoverVelocityOnlyModed, OpenLoopModed) {
  using M = TestType;
  static_assert(RegisteredModes::size == 5, "a new mode: add it to this test's list");
  constexpr TrimRequirement requirement = ModeProperties<M>::trim;
  const Trim<double> trim = requirement == TrimRequirement::hover            ? Trim<double>{}
                            : requirement == TrimRequirement::zero_body_rate ? f16_level
                                                                             : test::f16_trim();
  const auto body = requirement == TrimRequirement::hover ? test::lynx() : test::f16();
  const auto mode = M::create(body, trim, test::paper_weights(), gains);
  REQUIRE(mode.ok());
  auto c = SampledController<M>::create(mode.value());
  REQUIRE(c.ok());
  static_assert(SampledController<M>::uses_attitude == ModeProperties<M>::has_attitude, "q checked iff read");
  test::Random rng(45);
  for (int i = 0; i < 100; ++i) {
    const V3 velocity = trim.velocity + rng.vector3<double>(20), rate = trim.body_rate + rng.vector3<double>(0.2);
    const Quaternion<double> q = rng.quaternion<double>();
    const Command<double> u = c.value().update(measured(velocity, rate, q));
    const Deviation<double> d{velocity - trim.velocity, rate - trim.body_rate, q};
    CHECK(u.stacked() == mode.value().control(M::state(d)));  // the same arithmetic: bitwise
    CHECK(u.status.clean());
    // A NaN attitude: rejected by the laws that read q, ignored by the others.
    const Command<double> v = c.value().update(measured(velocity, rate, Quaternion<double>(kNaN, 0, 0, 0)));
    CHECK(v.status.rejected() == ModeProperties<M>::has_attitude);
    if (!ModeProperties<M>::has_attitude) CHECK(v.stacked() == u.stacked());
  }
}
