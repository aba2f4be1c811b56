#pragma once
// No-heap proof, control/sampled_controller.hpp: the flight-software controller of every mode
// allocates nothing: create (success and refusal), update (clean, saturated, rejected, rescaled
// quaternion), compute, reset. Included by no_heap_<scalar>.test.cpp with NLHINF_PROOF_SCALAR
// defined; tests/control/sampled_controller.test.cpp holds the correctness tests.
#include "no_heap_common.hpp"

namespace {
/// Runs every entry point of a sampled controller of `mode` under the heap detector.
template <class Controller, class Mode>
void sampled_controller_allocates_nothing(const Mode& mode, const Trim<typename Controller::Scalar>& trim) {
  using S = typename Controller::Scalar;
  SaturationLimits<S> limits;
  limits.force = Vector3<S>::Constant(S(1e-3));
  limits.moment = Vector3<S>::Constant(S(1e-3));
  SaturationLimits<S> bad = limits;
  bad.moment(1) = S(0);

  Result<Controller> made, refused;
  NLHINF_CHECK_NO_HEAP(made = Controller::create(mode, limits));
  NLHINF_CHECK_NO_HEAP(refused = Controller::create(mode, bad));
  REQUIRE(made.ok());
  CHECK(refused.status == Status::non_positive_limit);
  Controller& c = made.value;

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
  CHECK(pure.stacked().allFinite());
  CHECK(c.consecutive_rejections() == 0);
}
}  // namespace

TEMPLATE_TEST_CASE("control: the sampled-data controller of every mode allocates nothing", "[no-heap]",
                   NLHINF_PROOF_SCALAR) {
  using S = TestType;
  const NormalizedF16<S> f16;
  const DesignWeights<S> w = fx::paper_weights<S>();
  Trim<S> level = f16.trim;
  level.body_rate.setZero();
  const Trim<S> hover{};
  const MassProperties<S> lynx = fx::lynx<S>();
  sampled_controller_allocates_nothing<SampledVelocityBodyRateController<S>>(
      VelocityBodyRateMode<S>::create(f16.body, f16.trim, w, fx::stabilizing_gains<S>()).value, f16.trim);
  sampled_controller_allocates_nothing<SampledVelocityAttitudeController<S>>(
      VelocityAttitudeMode<S>::create(f16.body, level, w, fx::stabilizing_gains<S>()).value, level);
  sampled_controller_allocates_nothing<SampledHoverController<S>>(
      HoverMode<S>::create(lynx, w, fx::stabilizing_gains<S>()).value, hover);
  sampled_controller_allocates_nothing<SampledHoverVelocityController<S>>(
      HoverVelocityLoop<S>::create(lynx, w, fx::stabilizing_gains<S>()).value, hover);
  sampled_controller_allocates_nothing<SampledHoverAttitudeController<S>>(
      HoverAttitudeLoop<S>::create(lynx, w, fx::stabilizing_gains<S>()).value, hover);
}
