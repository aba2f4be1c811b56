// The value types around the driver: the time structure of a run (sim::SegmentSchedule, the
// output times), the metrics of a run (sim::MetricsRecorder, sim::Metrics) and the checks of the
// options (sim::validate). Cheap: no integrator is instantiated here.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "nlhinf/sim/metrics.hpp"
#include "nlhinf/sim/options.hpp"
#include "nlhinf/sim/sampled_loop.hpp"
#include "nlhinf/sim/schedule.hpp"
#include "sim/sim_fixtures.hpp"

using namespace nlhinf;
using namespace nlhinf::test;
using V3 = Vector3<double>;

namespace {

/// Every segment of a schedule, in order.
std::vector<sim::Segment> segments_of(sim::SegmentSchedule schedule) {
  std::vector<sim::Segment> all;
  sim::Segment s;
  while (schedule.next(s)) all.push_back(s);
  return all;
}

}  // namespace

TEST_CASE("SegmentSchedule: holds of 0.01 s over 0.05 s are 5 segments, each opening a hold, an output at each end") {
  const sim::SegmentSchedule schedule(0.05, 0.01, 0.01);
  CHECK(schedule.hold_count() == 5);
  CHECK_FALSE(schedule.sample_at_start());
  CHECK(schedule.duration() == 0.05);
  CHECK(schedule.tolerance() == Approx(1e-11).epsilon(1e-12));
  CHECK(schedule.outputs() == std::vector<double>{0.01, 0.02, 0.03, 0.04, 0.05});
  const auto all = segments_of(schedule);
  REQUIRE(all.size() == 5);
  for (std::size_t k = 0; k < all.size(); ++k) {
    INFO("segment " << k);
    CHECK(all[k].begin == sim::TimeGrid(0.01).at(std::int64_t(k)));
    CHECK(all[k].end == sim::TimeGrid(0.01).at(std::int64_t(k + 1)));  // 0.03 exactly, not 3 × 0.01
    CHECK(all[k].new_noise);
    CHECK_FALSE(all[k].sample_at_end);
    CHECK(all[k].interior_begin == k);
    CHECK(all[k].interior_end == k);  // no output inside
    CHECK(all[k].output_at_end);
  }
  CHECK(all[2].end == 0.03);
  CHECK(all.back().end == 0.05);
}

TEST_CASE(
    "SegmentSchedule: controller samples at 300 Hz and holds of 0.01 s give the union of both grids, a sample at "
    "t = 0 and at every segment end") {
  // Samples t_k = k/300 (one correctly rounded division each): every third one is a hold
  // boundary (3/300 and 1/100 are the same double), so the 0.05 s run has 15 segments, a new hold
  // at every third, every one ending on a sample, the last at T = 15/300.
  const sim::SegmentSchedule schedule(0.05, 0.01, 0.01, 300);
  CHECK(schedule.sample_at_start());  // t = 0 is a sample instant, before the first output
  CHECK(schedule.hold_count() == 5);
  CHECK(schedule.tolerance() == Approx(1e-9 / 300).epsilon(1e-12));  // 1e-9 of the shortest interval, 1/f_s
  const auto all = segments_of(schedule);
  REQUIRE(all.size() == 15);
  for (std::size_t k = 0; k < all.size(); ++k) {
    INFO("segment " << k);
    CHECK(all[k].end == Approx(double(k + 1) / 300).margin(1e-15));
    CHECK(all[k].new_noise == (k % 3 == 0));
    CHECK(all[k].sample_at_end);
    CHECK(all[k].output_at_end == (k % 3 == 2));
    CHECK(all[k].interior_begin == all[k].interior_end);
    if (k > 0) CHECK(all[k].begin == all[k - 1].end);
  }
  CHECK(all[2].end == 0.01);  // the hold boundary itself
  CHECK(all.back().end == 0.05);
  // T off the sample grid: no sample at T, the last segment ends at T.
  const auto odd = segments_of(sim::SegmentSchedule(0.025, 0.01, 0.01, 300));
  REQUIRE(odd.size() == 8);  // samples at 1/300 … 7/300 = 0.0233, then T = 0.025
  CHECK(odd.back().end == 0.025);
  CHECK_FALSE(odd.back().sample_at_end);
  CHECK(odd.back().output_at_end);
  CHECK(odd[6].sample_at_end);
}

TEST_CASE("SegmentSchedule: boundaries within 1e-9 of the shorter interval are one instant, farther ones are not") {
  // Samples at k/f_s with f_s = 100 (1 + 1e-10) Hz miss the 0.01 s hold boundaries by k·1e-12 s,
  // within the tolerance 1e-9 × 0.01 s: the same instants, 5 segments, each ending on a sample.
  const auto merged = segments_of(sim::SegmentSchedule(0.05, 0.01, 0.01, 100 * (1 + 1e-10)));
  REQUIRE(merged.size() == 5);
  for (const auto& s : merged) {
    CHECK(s.new_noise);
    CHECK(s.sample_at_end);
    CHECK(s.output_at_end);
  }
  CHECK(merged[2].end == 0.03);  // the hold grid's instant is kept
  // 1e-7 relative: 1e-9 s per sample, 100 times the tolerance: a sliver segment before each hold
  // boundary (the sample first, then the hold), twice as many segments.
  const auto apart = segments_of(sim::SegmentSchedule(0.05, 0.01, 0.01, 100 * (1 + 1e-7)));
  REQUIRE(apart.size() == 10);
  CHECK(apart[0].end == Approx(0.01 / (1 + 1e-7)).epsilon(1e-15));
  CHECK(apart[0].sample_at_end);
  CHECK_FALSE(apart[0].output_at_end);
  CHECK(apart[1].end == 0.01);
  CHECK_FALSE(apart[1].new_noise);
  CHECK_FALSE(apart[1].sample_at_end);
  CHECK(apart[1].output_at_end);
  CHECK(apart[2].new_noise);
}

TEST_CASE("SegmentSchedule: outputs inside a segment and at its end, by index into outputs()") {
  // Holds of 0.05 s, outputs every 0.01 s over 0.1 s: two segments, four outputs inside each.
  const sim::SegmentSchedule schedule(0.1, 0.01, 0.05);
  const auto& out = schedule.outputs();
  REQUIRE(out.size() == 10);
  const auto all = segments_of(schedule);
  REQUIRE(all.size() == 2);
  CHECK(all[0].interior_begin == 0);
  CHECK(all[0].interior_end == 4);  // 0.01 … 0.04
  CHECK(all[0].output_at_end);      // out[4] = 0.05
  CHECK(out[all[0].interior_end] == 0.05);
  CHECK(all[1].interior_begin == 5);
  CHECK(all[1].interior_end == 9);
  CHECK(out[all[1].interior_end] == 0.1);
  // An output step that is not a multiple of the hold: the outputs fall inside segments.
  const sim::SegmentSchedule offset(0.1, 0.03, 0.02);
  CHECK(offset.outputs() == std::vector<double>{0.03, 0.06, 0.09, 0.1});
  const auto parts = segments_of(offset);
  REQUIRE(parts.size() == 5);
  CHECK(parts[1].interior_end - parts[1].interior_begin == 1);  // 0.03 inside [0.02, 0.04)
  CHECK_FALSE(parts[1].output_at_end);
  CHECK(parts[2].output_at_end);                                // 0.06 at the end of [0.04, 0.06)
  CHECK(parts[4].interior_end - parts[4].interior_begin == 1);  // 0.09 inside [0.08, 0.1)
  CHECK(parts[4].output_at_end);                                // and T
}

TEST_CASE("SegmentSchedule: a duration that is not a multiple of the hold ends with a shorter hold") {
  const sim::SegmentSchedule schedule(0.025, 0.01, 0.01);
  CHECK(schedule.hold_count() == 3);
  CHECK(schedule.outputs() == std::vector<double>{0.01, 0.02, 0.025});
  const auto all = segments_of(schedule);
  REQUIRE(all.size() == 3);
  CHECK(all[2].begin == 0.02);
  CHECK(all[2].end == 0.025);
  CHECK(all[2].new_noise);
  CHECK(all[2].output_at_end);
  const sim::SegmentSchedule longer(0.1, 0.1, 0.03);
  CHECK(longer.hold_count() == 4);  // 0.03, 0.06, 0.09, then 0.01 to T
  const auto parts = segments_of(longer);
  REQUIRE(parts.size() == 4);
  CHECK(parts[2].end == 0.09);
  CHECK(parts[3].end == 0.1);
  CHECK(parts[3].output_at_end);
  // A duration shorter than one hold: one segment.
  CHECK(sim::SegmentSchedule(0.004, 0.001, 0.01).hold_count() == 1);
  // Within 1e-9 of a hold of the grid, T is on it (60 s of 0.01 s holds: 6000, not 6001).
  CHECK(sim::SegmentSchedule(60, 0.01, 0.01).hold_count() == 6000);
  CHECK(sim::SegmentSchedule(60 + 1e-13, 0.01, 0.01).hold_count() == 6000);
}

TEST_CASE("SegmentSchedule: output times and segment ends are exact decimals (0.3, not 0.30000000000000004)") {
  const sim::SegmentSchedule schedule(1.0, 0.1, 0.1);
  CHECK(schedule.outputs()[2] == 0.3);
  const auto all = segments_of(schedule);
  REQUIRE(all.size() == 10);
  CHECK(all[2].end == 0.3);
  CHECK(all[3].begin == 0.3);
  CHECK(all[6].end == 0.7);
  CHECK(all.back().end == 1.0);
  for (std::size_t k = 0; k < schedule.outputs().size(); ++k)
    CHECK(schedule.outputs()[k] == double(k + 1) / 10);  // (k + 1)/10 correctly rounded
}

TEST_CASE("schedule_of: the schedule the driver uses for a loop and its options") {
  const Design d = f16_design();
  const auto loop = make_loop<Mode1>(d, sim::NoGust<double>());
  sim::SimulationOptions o = cvode_options(sim::Method::adams, 1, 0.1, 0, 1e-8, 1e-10);
  CHECK(segments_of(sim::schedule_of(loop, o)).size() == 1);  // CVODE without noise: one segment
  o.method = sim::Method::rk4_hold;
  CHECK(segments_of(sim::schedule_of(loop, o)).size() == 10);  // fixed step without noise: the output step
  o.hold = 0.01;
  CHECK(segments_of(sim::schedule_of(loop, o)).size() == 100);
  const auto controller = SampledController<Mode1>::create(loop.mode(), {}).value();
  const sim::SampledLoop<Mode1, sim::NoGust<double>> sampled(loop, controller, 300);
  const auto s = sim::schedule_of(sampled, o);
  CHECK(s.sample_at_start());
  CHECK(segments_of(s).size() == 300);  // 1 s at 300 Hz: every hold boundary is also a sample
}

TEST_CASE(
    "MetricsRecorder: rms h1 and the L2 gain from the integrals, peaks over the observed outputs, the final state") {
  const Design d = f16_design();
  using Loop = sim::ClosedLoop<Mode1, sim::DrydenGust<double>>;
  const auto loop = make_loop<Mode1>(d, f16_dryden(d, 1750));
  sim::MetricsRecorder<Loop> recorder(loop);
  // Three outputs: h1 from the loop's own performance(), q off unit norm by up to 3e-9.
  const auto a = initial(loop, V3(10, 0, 0), V3::Zero(), Quaternion<double>(1 + 1e-9, 0, 0, 0));
  const auto b = initial(loop, V3(0, 30, 0), V3(0.01, 0, 0), Quaternion<double>(0, 1 - 3e-9, 0, 0));
  Loop::State c = initial(loop, V3(1, 2, 3), V3(0, 0.02, 0), quaternion_from_euler(Euler321<double>{0.5, 0, 0}));
  recorder.observe(a);
  recorder.observe(b);
  recorder.observe(c);
  constexpr int qi = Loop::quadrature_index;
  c(qi + 0) = 4.0e6;  // ∫h1² dt
  c(qi + 1) = 0.09;   // ∫h̄1² dt̄
  c(qi + 2) = 0.5;    // ∫z̄ᵀz̄ dt̄
  c(qi + 3) = 2.0;    // ∫d̄ᵀd̄ dt̄
  const double duration = 10;
  const sim::Metrics m = recorder.finish(c, duration);
  CHECK(m.rms_h1 == Approx(std::sqrt(4.0e6 / duration)).epsilon(1e-15));
  const double duration_bar = duration / d.normalization.time();  // T̄ = T U0/r_g
  CHECK(m.rms_h1_bar == Approx(std::sqrt(0.09 / duration_bar)).epsilon(1e-15));
  CHECK(m.z_energy == 0.5);
  CHECK(m.d_energy == 2.0);
  CHECK(m.l2_gain == Approx(0.5).epsilon(1e-15));  // sqrt(0.5/2)
  const double peak = std::max({loop.performance(a).h1, loop.performance(b).h1, loop.performance(c).h1});
  const double peak_bar =
      std::max({loop.performance(a).h1_bar, loop.performance(b).h1_bar, loop.performance(c).h1_bar});
  CHECK(peak == loop.performance(b).h1);  // σ = 30 ft/s: the largest
  CHECK(m.peak_h1 == peak);
  CHECK(m.peak_h1_bar == peak_bar);
  CHECK(m.max_quaternion_drift == Approx(3e-9).epsilon(1e-6));
  CHECK(m.final_sigma == Approx(std::sqrt(14.0)).epsilon(1e-15));
  CHECK(m.final_omega == Approx(0.02).epsilon(1e-15));
  CHECK(m.final_attitude_deg == Approx(0.5 * 180 / 3.141592653589793).epsilon(1e-13));
  CHECK(m.final_lyapunov == Approx(loop.sample(c).lyapunov).epsilon(1e-15));
  // Peak demands: the largest ‖u_σ‖ and ‖u_ω‖ of the law at the observed states (each its own
  // maximum: the force and the moment may peak at different outputs).
  const auto force = [&](const Loop::State& x) { return loop.control(x).head<3>().norm(); };
  const auto moment = [&](const Loop::State& x) { return loop.control(x).tail<3>().norm(); };
  CHECK(m.peak_force == std::max({force(a), force(b), force(c)}));
  CHECK(m.peak_moment == std::max({moment(a), moment(b), moment(c)}));
  CHECK(m.peak_force == force(b));  // σ = 30 ft/s
  CHECK(m.peak_force > 0);
  // The peaks are over the observed outputs only: the final state alone does not enter them.
  sim::MetricsRecorder<Loop> only_a(loop);
  only_a.observe(a);
  CHECK(only_a.finish(c, duration).peak_h1 == loop.performance(a).h1);
}

TEST_CASE("MetricsRecorder: without disturbance energy the L2 gain is NaN, not infinite or 0") {
  const Design d = f16_design();
  using Loop = sim::ClosedLoop<Mode1, sim::NoGust<double>>;
  const auto loop = make_loop<Mode1>(d, sim::NoGust<double>());
  sim::MetricsRecorder<Loop> recorder(loop);
  Loop::State x = initial(loop, V3(10, 0, 0), V3::Zero());
  recorder.observe(x);
  x(Loop::quadrature_index + 2) = 1.0;  // z energy, but no d energy
  const sim::Metrics m = recorder.finish(x, 1);
  CHECK(m.d_energy == 0);
  CHECK(std::isnan(m.l2_gain));
  CHECK(std::isfinite(m.rms_h1));
  // Open loop: no Lyapunov function, final E is NaN.
  const auto open = make_loop<OpenLoop>(d, sim::NoGust<double>());
  CHECK(std::isnan(sim::MetricsRecorder<decltype(open)>(open).finish(open.trim_state(), 1).final_lyapunov));
}

TEST_CASE("MetricsRecorder as the sink of a run: the metrics of the trajectory (F-16 mode 1, Dryden, rk4_hold)") {
  const Design d = f16_design();
  using Loop = sim::ClosedLoop<Mode1, sim::DrydenGust<double>>;
  const auto loop = make_loop<Mode1>(d, f16_dryden(d, 1750));
  const sim::SimulationOptions o = rk4_options(18, 2, 0.01, 0.01);
  const auto tr = rk4(loop, loop.trim_state(), o);
  REQUIRE(tr.report.ok());
  sim::MetricsRecorder<Loop> recorder(loop);
  double peak = 0;
  for (const auto& x : tr.x) {
    recorder.observe(x);
    peak = std::max(peak, loop.sample(x).h1);
  }
  const sim::Metrics m = recorder.finish(tr.x.back(), o.duration);
  const auto end = loop.sample(tr.x.back());
  CHECK(m.peak_h1 == peak);
  CHECK(m.rms_h1 == Approx(std::sqrt(end.integrals(0) / 2)).epsilon(1e-15));
  CHECK(m.l2_gain == Approx(std::sqrt(end.integrals(2) / end.integrals(3))).epsilon(1e-15));
  CHECK(m.l2_gain > 0);
  CHECK(m.l2_gain < d.weights.gamma);  // Theorem 1 (see the dissipation test)
  CHECK(m.max_quaternion_drift < 1e-12);
}

TEST_CASE(
    "MetricsRecorder: the dissipation margin is 1 - int z'z / (gamma^2 int d'd + 2 E_bar(x(0))), NaN without a "
    "storage") {
  const Design d = f16_design();
  using Loop = sim::ClosedLoop<Mode1, sim::NoGust<double>>;
  const auto loop = make_loop<Mode1>(d, sim::NoGust<double>());
  const Loop::State x0 = initial(loop, V3(10, -5, 2), V3(0.01, 0, -0.02));
  const double storage = loop.sample(x0).lyapunov_bar;
  REQUIRE(storage > 0);
  sim::MetricsRecorder<Loop> recorder(loop, x0);
  Loop::State x = x0;
  x(Loop::quadrature_index + 2) = 0.7 * storage;  // ∫z̄ᵀz̄
  x(Loop::quadrature_index + 3) = 0.1;            // ∫d̄ᵀd̄
  const sim::Metrics m = recorder.finish(x, 1);
  const double gamma = d.weights.gamma;
  CHECK(m.initial_storage == storage);
  CHECK(m.dissipation_margin == Approx(1 - 0.7 * storage / (gamma * gamma * 0.1 + 2 * storage)).epsilon(1e-15));
  // From the trim without disturbance the right-hand side is 0: no margin to speak of.
  sim::MetricsRecorder<Loop> at_trim(loop, loop.trim_state());
  CHECK(std::isnan(at_trim.finish(loop.trim_state(), 1).dissipation_margin));
  // Without x(0) (the one-argument recorder) or a storage function (open loop): NaN.
  CHECK(std::isnan(sim::MetricsRecorder<Loop>(loop).finish(x, 1).dissipation_margin));
  const auto open = make_loop<OpenLoop>(d, sim::NoGust<double>());
  CHECK(std::isnan(
      sim::MetricsRecorder<decltype(open)>(open, open.trim_state()).finish(open.trim_state(), 1).dissipation_margin));
}

TEST_CASE(
    "MetricsRecorder from x(0) != 0: the certified F-16 loop satisfies the dissipation inequality, with an L2 gain "
    "above gamma") {
  // From rest away from the trim the transient's z energy is not bounded by gamma^2 int d'd alone
  // (the L2 gain exceeds gamma), but the inequality with 2 E_bar(x(0)) holds (Theorem 1, Eq. 5).
  const Design d = f16_design();
  using Loop = sim::ClosedLoop<Mode1, sim::DrydenGust<double>>;
  const auto loop = make_loop<Mode1>(d, f16_dryden(d, 1750));
  const Loop::State x0 = initial(loop, V3(50, -20, 10), V3(0.2, -0.1, 0.1));
  const sim::SimulationOptions o = rk4_options(18, 2, 0.01, 0.01);
  const auto tr = rk4(loop, x0, o);
  REQUIRE(tr.report.ok());
  sim::MetricsRecorder<Loop> recorder(loop, x0);
  for (const auto& x : tr.x) recorder.observe(x);
  const sim::Metrics m = recorder.finish(tr.x.back(), o.duration);
  INFO("L2 gain " << m.l2_gain << ", dissipation margin " << m.dissipation_margin);
  CHECK(m.l2_gain > d.weights.gamma);
  CHECK(m.dissipation_margin > 0);
  CHECK(m.dissipation_margin < 1);
}

// ---- sim::validate(SimulationOptions): one test per problem ------------------------------------

namespace {
sim::SimulationOptions valid_options() { return cvode_options(sim::Method::adams, 1, 0.1, 0.01, 1e-8, 1e-10); }
}  // namespace

TEST_CASE("validate(SimulationOptions): the defaults and a typical run are valid (none)") {
  CHECK(sim::validate(sim::SimulationOptions{}) == sim::OptionsProblem::none);
  CHECK(sim::validate(valid_options()) == sim::OptionsProblem::none);
  sim::SimulationOptions o = valid_options();
  o.hold = 0;  // no gust noise
  o.output_step = o.duration;
  CHECK(sim::validate(o) == sim::OptionsProblem::none);
}

TEST_CASE("validate(SimulationOptions): duration not a finite number > 0") {
  for (const double bad :
       {0.0, -1.0, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    sim::SimulationOptions o = valid_options();
    o.duration = bad;
    INFO("duration " << bad);
    CHECK(sim::validate(o) == sim::OptionsProblem::duration);
  }
}

TEST_CASE("validate(SimulationOptions): output_step not > 0, above the duration, or more than 1e9 outputs") {
  for (const double bad : {0.0, -0.1, 1.5, std::numeric_limits<double>::quiet_NaN(), 1e-10}) {
    sim::SimulationOptions o = valid_options();
    o.output_step = bad;
    INFO("output_step " << bad);
    CHECK(sim::validate(o) == sim::OptionsProblem::output_step);
  }
}

TEST_CASE("validate(SimulationOptions): hold negative, not finite, or more than 1e9 holds") {
  for (const double bad :
       {-0.01, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN(), 1e-10}) {
    sim::SimulationOptions o = valid_options();
    o.hold = bad;
    INFO("hold " << bad);
    CHECK(sim::validate(o) == sim::OptionsProblem::hold);
  }
}

TEST_CASE("validate(SimulationOptions): substeps < 1") {
  sim::SimulationOptions o = valid_options();
  o.substeps = 0;
  CHECK(sim::validate(o) == sim::OptionsProblem::substeps);
  o.substeps = -3;
  CHECK(sim::validate(o) == sim::OptionsProblem::substeps);
}

TEST_CASE("validate(SimulationOptions): rtol or atol not a finite number > 0") {
  for (const double bad :
       {0.0, -1e-8, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    sim::SimulationOptions r = valid_options(), a = valid_options();
    r.cvode.rtol = bad;
    a.cvode.atol = bad;
    INFO("tolerance " << bad);
    CHECK(sim::validate(r) == sim::OptionsProblem::tolerances);
    CHECK(sim::validate(a) == sim::OptionsProblem::tolerances);
  }
}

TEST_CASE("validate(SimulationOptions): max_step negative or not finite") {
  for (const double bad : {-1.0, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    sim::SimulationOptions o = valid_options();
    o.cvode.max_step = bad;
    CHECK(sim::validate(o) == sim::OptionsProblem::max_step);
  }
}

TEST_CASE("validate(SimulationOptions): initial_step negative or not finite") {
  for (const double bad : {-1.0, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    sim::SimulationOptions o = valid_options();
    o.cvode.initial_step = bad;
    CHECK(sim::validate(o) == sim::OptionsProblem::initial_step);
  }
}

TEST_CASE("validate(SimulationOptions): max_steps < 1") {
  sim::SimulationOptions o = valid_options();
  o.cvode.max_steps = 0;
  CHECK(sim::validate(o) == sim::OptionsProblem::max_steps);
}

TEST_CASE("validate(SimulationOptions): the first problem found is reported (the order of OptionsProblem)") {
  sim::SimulationOptions o = valid_options();
  o.cvode.max_steps = 0;
  o.substeps = 0;
  o.duration = -1;
  CHECK(sim::validate(o) == sim::OptionsProblem::duration);
  o.duration = 1;
  CHECK(sim::validate(o) == sim::OptionsProblem::substeps);
}
