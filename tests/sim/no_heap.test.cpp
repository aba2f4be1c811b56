// No-heap proof for the real-time part of nlhinf::sim (STYLE.md points 3 and 5): the closed-loop
// right-hand side, a sample, re-normalization, rk4_hold and exponential_rk4, for every mode and gust model, run
// without touching the heap (Eigen's EIGEN_RUNTIME_NO_MALLOC check and counting operator new;
// tests/proofs/no_heap.hpp). Built as its own program: the detector replaces operator new.
#include "proofs/no_heap_catch.hpp"

#include <optional>

#include "nlhinf/sim/exponential_rk4.hpp"
#include "nlhinf/sim/metrics.hpp"
#include "nlhinf/sim/sampled_loop.hpp"
#include "sim/sim_fixtures.hpp"

using namespace nlhinf;
using namespace nlhinf::test;
using V3 = Vector3<double>;

namespace {

template <class Loop>
void check_loop(const Loop& loop) {
  typename Loop::State x = initial(loop, V3(10, -5, 2), V3(0.1, -0.05, 0.02), Quaternion<double>(0.9, 0.1, 0.3, 0.2));
  typename Loop::State dx = Loop::State::Zero();
  typename Loop::Noise n = Loop::Noise::Constant(1.0);
  typename Loop::Sample s;
  sim::Rk4HoldResult r;
  std::optional<Loop> twin;  // no default constructor: made inside the measured window
  sim::Metrics m;
  NLHINF_CHECK_NO_HEAP(dx = loop.derivative(x, n));
  NLHINF_CHECK_NO_HEAP(s = loop.sample(x));
  NLHINF_CHECK_NO_HEAP(Loop::normalize_attitude(x));
  NLHINF_CHECK_NO_HEAP(r = sim::rk4_hold(loop, x, n, 0.01, 18));
  NLHINF_CHECK_NO_HEAP(twin.emplace(loop.uncontrolled()));
  // The metrics of a run, as an embedding user computes them.
  NLHINF_CHECK_NO_HEAP(sim::MetricsRecorder<Loop> recorder(loop); recorder.observe(x); m = recorder.finish(x, 1.0));
  // exponential_rk4: the setup (linearization, φ-functions) and the steps.
  std::optional<Result<sim::ExponentialRk4<Loop>>> etd;
  NLHINF_CHECK_NO_HEAP(etd.emplace(sim::ExponentialRk4<Loop>::create(loop, 0.01)));
  REQUIRE(etd->ok());
  NLHINF_CHECK_NO_HEAP(x = etd->value().step(x, n));
  NLHINF_CHECK_NO_HEAP(x = etd->value().step(x, n, etd->value().main_coefficients()));
  CHECK(r.ok());
  CHECK(std::isfinite(dx.sum() + s.h1 + m.peak_h1));
  CHECK(!twin->controlled());
}

}  // namespace

TEST_CASE(
    "sim: the closed-loop right-hand side, samples, rk4_hold and exponential_rk4 allocate nothing (every law, every "
    "gust model)",
    "[no-heap]") {
  const Design f16 = f16_design();
  const Design f16_attitude = f16_design(Gains::bounds, true);
  const Design lynx = lynx_design();
  check_loop(make_loop<Mode1>(f16, sim::NoGust<double>()));
  check_loop(make_loop<Mode1>(f16, f16_dryden(f16, 1750)));
  check_loop(make_loop<Mode1>(f16, hover_gauss_markov()));
  check_loop(make_loop<Mode2>(f16_attitude, f16_dryden(f16_attitude, 500)));
  check_loop(make_loop<Hover>(lynx, hover_gauss_markov()));
  check_loop(make_loop<HoverVelocity>(lynx, sim::NoGust<double>()));
  check_loop(make_loop<OpenLoop>(f16, f16_dryden(f16, 1750)));
}

namespace {
template <class Mode, class Gust>
void check_sampled_loop(const sim::ClosedLoop<Mode, Gust>& loop) {
  using Loop = sim::SampledLoop<Mode, Gust>;
  SaturationLimits<double> limits;
  limits.force.setConstant(1.0);  // lbf: every mode's command saturates
  limits.moment.setConstant(100.0);
  const auto controller = SampledController<Mode>::create(loop.mode(), limits);
  REQUIRE(controller.ok());
  std::optional<Loop> made;
  NLHINF_CHECK_NO_HEAP(made.emplace(loop, controller.value(), 200.0));
  const Loop& sampled = *made;
  typename Loop::State x =
      initial(sampled, V3(10, -5, 2), V3(0.1, -0.05, 0.02), Quaternion<double>(0.9, 0.1, 0.3, 0.2));
  typename Loop::State dx = Loop::State::Zero();
  const typename Loop::Noise n = Loop::Noise::Constant(1.0);
  typename Loop::Sample s;
  ControllerStatus status;
  sim::Rk4HoldResult r;
  NLHINF_CHECK_NO_HEAP(status = sampled.hold(x));
  NLHINF_CHECK_NO_HEAP(dx = sampled.derivative(x, n));
  NLHINF_CHECK_NO_HEAP(s = sampled.sample(x));
  NLHINF_CHECK_NO_HEAP(Loop::normalize_attitude(x));
  NLHINF_CHECK_NO_HEAP(r = sim::rk4_hold(sampled, x, n, 0.005, 4));
  CHECK(status.any_saturated());
  CHECK(r.ok());
  CHECK(std::isfinite(dx.sum() + s.h1));
  CHECK(Loop::counts(x).samples == 1);
}
}  // namespace

TEST_CASE(
    "sim: the sampled-data loop's sample-and-hold, right-hand side and rk4_hold allocate nothing (every mode law)",
    "[no-heap]") {
  const Design f16 = f16_design();
  const Design f16_attitude = f16_design(Gains::bounds, true);
  const Design lynx = lynx_design();
  check_sampled_loop(make_loop<Mode1>(f16, f16_dryden(f16, 1750)));
  check_sampled_loop(make_loop<Mode2>(f16_attitude, sim::NoGust<double>()));
  check_sampled_loop(make_loop<Hover>(lynx, hover_gauss_markov()));
  check_sampled_loop(make_loop<HoverVelocity>(lynx, sim::NoGust<double>()));
}
