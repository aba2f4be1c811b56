#pragma once
// No-heap proof, control/sampled_controller.hpp: the flight-software controller of every registered
// mode allocates nothing: create (success and refusal), update (clean, saturated, rejected,
// rescaled quaternion), compute, reset. Included by no_heap_<scalar>.test.cpp with
// NLHINF_PROOF_SCALAR defined; tests/control/sampled_controller.test.cpp holds the correctness tests.
#include "no_heap_common.hpp"

namespace {
/// Runs every entry point of the sampled controller of `mode` under the heap detector.
template <class Mode>
void sampled_controller_allocates_nothing(const Mode& mode) {
  using Controller = SampledController<Mode>;
  using S = typename Controller::Scalar;
  INFO("mode " << ModeProperties<Mode>::name);
  const Trim<S>& trim = mode.trim();
  SaturationLimits<S> limits;
  limits.force = Vector3<S>::Constant(S(1e-3));
  limits.moment = Vector3<S>::Constant(S(1e-3));
  SaturationLimits<S> bad = limits;
  bad.moment(1) = S(0);

  Result<Controller> made = unset<Controller>(), refused = unset<Controller>();
  NLHINF_CHECK_NO_HEAP(made = Controller::create(mode, limits));
  NLHINF_CHECK_NO_HEAP(refused = Controller::create(mode, bad));
  REQUIRE(made.ok());
  CHECK(refused.status() == Status::non_positive_limit);
  Controller& c = made.value();

  Measurement<S> m;
  m.velocity = trim.velocity + Vector3<S>(S(0.1), S(-0.05), S(0.02));
  m.body_rate = trim.body_rate + Vector3<S>(S(0.01), S(-0.02), S(0.03));
  m.attitude = quaternion_from_euler(Euler321<S>{S(0.3), S(-0.1), S(0.2)});
  Command<S> clean, rejected, rescaled, pure;
  NLHINF_CHECK_NO_HEAP(clean = c.update(m));
  Measurement<S> nan = m;
  nan.velocity(0) = std::numeric_limits<S>::quiet_NaN();
  NLHINF_CHECK_NO_HEAP(rejected = c.update(nan));
  Measurement<S> off = m;
  off.attitude *= S(1.5);
  NLHINF_CHECK_NO_HEAP(rescaled = c.update(off));
  NLHINF_CHECK_NO_HEAP(pure = c.compute(m, c.last()));
  NLHINF_CHECK_NO_HEAP(c.reset());
  CHECK(clean.stacked().allFinite());
  CHECK(rejected.status.rejected());
  CHECK(rejected.stacked() == clean.stacked());
  CHECK(rescaled.stacked().allFinite());
  CHECK(rescaled.status.renormalized() == Controller::uses_attitude);
  CHECK(pure.stacked().allFinite());
  CHECK(c.consecutive_rejections() == 0);
}
}  // namespace

TEMPLATE_TEST_CASE("control: the sampled-data controller of every mode allocates nothing", "[no-heap]",
                   NLHINF_PROOF_SCALAR) {
  using S = TestType;
  const DesignWeights<S> w = fx::paper_weights<S>();
  int controllers = 0;
  for_each_mode([&](auto tag) {  // every registered mode, at a problem it accepts
    using Mode = typename decltype(tag)::template type<S>;
    const fx::NormalizedVehicle<S> v = fx::vehicle_for<Mode>();
    const Result<Mode> mode = Mode::create(v.body, v.trim, w, fx::stabilizing_gains<S>());
    REQUIRE(mode.ok());
    sampled_controller_allocates_nothing(mode.value());
    ++controllers;
  });
  CHECK(controllers == int(ModeId::count()));
  // The aliases name the same controllers.
  static_assert(std::is_same_v<SampledHoverVelocityController<S>, SampledController<HoverVelocityOnlyMode<S>>>);
}
