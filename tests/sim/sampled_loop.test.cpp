// The sampled-data loop (sim/sampled_loop.hpp): the flight-software controller in the closed loop,
// its command held between samples t_k = k/f_s, the integrators restarted at the union of noise
// holds and sample instants; the sampled loop tends to the continuous one at first order in 1/f_s
// (zero-order hold), and saturation costs what the paper's unbounded-u proof assumes away.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "nlhinf/sim/sampled_loop.hpp"
#include "sim/sim_fixtures.hpp"

using namespace nlhinf;
using namespace nlhinf::test;
using V3 = Vector3<double>;

namespace {

template <class Mode, class Gust>
using Sampled = sim::SampledLoop<Mode, Gust>;

template <class Mode, class Gust>
Sampled<Mode, Gust> sampled(const sim::ClosedLoop<Mode, Gust>& loop, double rate,
                            const SaturationLimits<double>& limits = {}) {
  const auto c = SampledController<Mode>::create(loop.mode(), limits);
  REQUIRE(c.ok());
  return Sampled<Mode, Gust>(loop, c.value(), rate);
}

/// Runs any loop (continuous or sampled) with the gust noise of (seed 1, run 0), with CVODE or
/// rk4_hold as o.method says (the fixture's steppers).
template <class Loop>
Trajectory<Loop> run(const Loop& loop, const typename Loop::State& x0, const sim::SimulationOptions& o) {
  return o.method == sim::Method::rk4_hold ? rk4(loop, x0, o) : cvode(loop, x0, o);
}

/// max over common output times of ‖[σ; ω](sampled) − [σ; ω](continuous)‖∞, each block relative
/// to its own peak in the continuous run.
template <class S, class C>
double vehicle_error(const Trajectory<S>& s, const Trajectory<C>& c) {
  double es = 0, ew = 0, ss = 0, sw = 0;
  REQUIRE(s.x.size() == c.x.size());
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    es = std::max(es, (s.x[i].template segment<3>(0) - c.x[i].template segment<3>(0)).cwiseAbs().maxCoeff());
    ew = std::max(ew, (s.x[i].template segment<3>(3) - c.x[i].template segment<3>(3)).cwiseAbs().maxCoeff());
    ss = std::max(ss, c.x[i].template segment<3>(0).cwiseAbs().maxCoeff());
    sw = std::max(sw, c.x[i].template segment<3>(3).cwiseAbs().maxCoeff());
  }
  return std::max(es / ss, ew / sw);
}

}  // namespace

TEST_CASE("sampled loop: the held command is the controller's at the last sample instant, constant in between") {
  // F-16 mode 2 at 1.1 x the bounds: its fastest closed-loop pole is λ ≈ 1.9e3 /s, so 2 kHz
  // (λΔt ≈ 0.95 < 2: a stable zero-order hold).
  const Design d = f16_design(Gains::bounds, true);
  const auto loop = make_loop<Mode2>(d, sim::NoGust<double>());
  const double rate = 2000;
  const auto s = sampled(loop, rate);
  const Quaternion<double> q0 = quaternion_from_euler(Euler321<double>{0.3, -0.2, 0.1});
  const auto x0 = initial(s, V3(20, -5, 3), V3(0.05, -0.02, 0.04), q0);
  // Outputs 4 per sample: every 4th on a sample instant.
  const auto tr = run(s, x0, rk4_options(4, 0.025, 0.000125, 0));
  REQUIRE(tr.report.ok());
  REQUIRE(tr.x.size() == 201);
  Vector6<double> held = Vector6<double>::Zero();
  for (std::size_t i = 0; i < tr.x.size(); ++i) {
    const auto& x = tr.x[i];
    const Vector6<double> u = decltype(s)::control(x);
    if (i % 4 == 0) {
      // At t_k: the law of Eq. (45) on the state there (σ from Σ − Σ0: rounding of |Σ0| = 500 ft/s).
      const Vector6<double> law = loop.mode().control(Mode2::state(decltype(s)::deviation(x)));
      for (int a = 0; a < 6; ++a) CHECK(u(a) == Approx(law(a)).epsilon(1e-12).margin(1e-9 * law.cwiseAbs().maxCoeff()));
      held = u;
      CHECK(s.sample(x).control == u);
    } else {
      CHECK(u == held);  // bitwise: held between samples
    }
  }
  // t = k/2000, k = 0..50: 51 samples, none saturated or rejected.
  const sim::SampleCounts n = decltype(s)::counts(tr.x.back());
  CHECK(n.samples == 51);
  CHECK(n.saturated == 0);
  CHECK(n.rejected == 0);
}

TEST_CASE(
    "sampled loop: the integrators restart at the union of noise holds and sample instants (rk4_hold, Adams, BDF "
    "agree)") {
  const Design d = f16_design(Gains::paper);  // slow enough for 30 Hz (fastest pole 9.4 /s)
  const auto loop = make_loop<Mode1>(d, f16_dryden(d, 1750));
  const auto s = sampled(loop, 30);  // 1/30 s: not on the 0.01 s hold grid
  const auto x0 = initial(s, V3(10, 2, -1), V3(0.01, 0, -0.01));
  const auto rk4 = run(s, x0, rk4_options(16, 1.0, 0.1, 0.01));
  const auto adams = run(s, x0, cvode_options(sim::Method::adams, 1.0, 0.1, 0.01, 1e-10, 1e-12));
  const auto bdf = run(s, x0, cvode_options(sim::Method::bdf, 1.0, 0.1, 0.01, 1e-10, 1e-12));
  REQUIRE(rk4.report.ok());
  REQUIRE(adams.report.ok());
  REQUIRE(bdf.report.ok());
  // Boundaries in (0, 1]: 100 holds, 30 samples, 10 in common (t = 0.1 j): 120 segments.
  CHECK(rk4.report.statistics.segments == 120);
  CHECK(adams.report.statistics.segments == 120);
  CHECK(bdf.report.statistics.segments == 120);
  CHECK(decltype(s)::counts(rk4.x.back()).samples == 31);  // t = k/30, k = 0..30
  // Same trajectory to the integrators' accuracy (a missed restart would cost O(Δu) = 1e-2).
  CHECK(vehicle_error(adams, rk4) < 1e-7);
  CHECK(vehicle_error(bdf, rk4) < 1e-7);
  // And the gusts are the same draws as the continuous loop's (the held noise sequence is
  // unchanged): the gust filter states agree to RK4's truncation error at the two step sizes.
  constexpr int ng = sim::DrydenGust<double>::state_size;
  const Vector<double, ng> gust_sampled = decltype(s)::continuous_state(rk4.x.back()).segment<ng>(6);
  const Vector<double, ng> gust_continuous =
      run(loop, initial(loop, V3(10, 2, -1), V3(0.01, 0, -0.01)), rk4_options(16, 1.0, 0.1, 0.01))
          .x.back()
          .segment<ng>(6);
  CHECK((gust_sampled - gust_continuous).cwiseAbs().maxCoeff() < 1e-9 * gust_continuous.cwiseAbs().maxCoeff());
}

TEST_CASE("sampled loop: exponential_rk4 refuses a sampled loop with a message") {
  const Design d = f16_design();
  const auto loop = make_loop<Mode1>(d, sim::NoGust<double>());
  const auto s = sampled(loop, 100);
  for (const sim::Method m : {sim::Method::exponential_rk4, sim::Method::exponential_rk4_gust}) {
    sim::SimulationOptions o = rk4_options(4, 0.1, 0.01, 0);
    o.method = m;
    const auto tr = simulate(s, initial(s, V3(1, 0, 0), V3::Zero()), o);  // sim::simulate's dispatch
    CHECK(tr.report.status == sim::IntegrationStatus::setup_failure);
    CHECK(tr.report.message.find("exponential_rk4") != std::string::npos);
  }
}

TEST_CASE("sampled loop: tends to the continuous loop at first order in 1/f_s (zero-order hold), 50 to 400 Hz") {
  // The F-16, mode 1, at the paper's printed gains (Sec. VII.D.1; fastest closed-loop pole 9.4 /s,
  // so λΔt ≤ 0.19 at 50 Hz), from a 10 ft/s, 0.05 rad/s error: the state error of a ZOH is O(Δt)
  // (the held u lags the continuous one by u̇ Δt/2 on average).
  const Design d = f16_design(Gains::paper);
  const auto loop = make_loop<Mode1>(d, sim::NoGust<double>());
  const Quaternion<double> q0 = identity_quaternion<double>();
  const auto xc0 = initial(loop, V3(10, -4, 3), V3(0.05, -0.03, 0.04), q0);
  const auto o = cvode_options(sim::Method::adams, 10.0, 0.02, 0, 1e-11, 1e-13);
  const auto continuous = run(loop, xc0, o);
  REQUIRE(continuous.report.ok());
  const double rates[] = {50, 100, 200, 400};
  std::vector<double> errors;
  for (const double f : rates) {
    const auto s = sampled(loop, f);
    const auto tr = run(s, initial(s, V3(10, -4, 3), V3(0.05, -0.03, 0.04), q0), o);
    REQUIRE(tr.report.ok());
    errors.push_back(vehicle_error(tr, continuous));
  }
  for (std::size_t i = 0; i < errors.size(); ++i) {
    const double order = i == 0 ? 0 : std::log2(errors[i - 1] / errors[i]);
    std::printf(
        "sampled loop (F-16 mode 1, printed gains): f_s = %3.0f Hz, max relative error %.4e, observed order %.3f\n",
        rates[i], errors[i], order);
    if (i > 0) {
      INFO("f_s = " << rates[i] << " Hz, error " << errors[i] << ", previous " << errors[i - 1]);
      CHECK(order == Approx(1).margin(0.1));  // first order: halving Δt halves the error
    }
  }
  CHECK(errors.back() < 1e-2);
}

TEST_CASE(
    "sampled loop: a zero-order hold destabilizes the 1.1 x bounds F-16 design below f_s = λmax/2 (≈ 609 Hz), not "
    "above") {
  // Mode 1 at 1.1 x Eq. (30): closed-loop poles down to λ ≈ −1218 /s. A ZOH of u = −K x_k on the
  // nearly integrating plant maps x_{k+1} ≈ (1 − λΔt) x_k: unstable once λΔt > 2. The continuous
  // law's certificate says nothing about that; the sample rate has to be chosen with λmax.
  const Design d = f16_design();
  const auto loop = make_loop<Mode1>(d, sim::NoGust<double>());
  const auto x0 = initial(loop, V3(10, -4, 3), V3(0.05, -0.03, 0.04));
  const auto o = rk4_options(4, 1.0, 0.01, 0);
  const auto slow = sampled(loop, 400);   // λΔt ≈ 3.0
  const auto fast = sampled(loop, 1000);  // λΔt ≈ 1.2
  const auto diverged = run(slow, initial(slow, V3(10, -4, 3), V3(0.05, -0.03, 0.04)), o);
  const auto converged = run(fast, initial(fast, V3(10, -4, 3), V3(0.05, -0.03, 0.04)), o);
  const auto continuous = run(loop, x0, rk4_options(40, 1.0, 0.01, 0));  // RK4 needs λh < 2.78 there
  CHECK(diverged.report.status == sim::IntegrationStatus::non_finite_state);
  REQUIRE(converged.report.ok());
  REQUIRE(continuous.report.ok());
  const double final_fast = converged.x.back().segment<6>(0).norm();
  const double final_continuous = continuous.x.back().segment<6>(0).norm();
  CHECK(final_fast < 1e-3 * x0.segment<6>(0).norm());
  std::printf("sampled loop (F-16 mode 1, 1.1 x bounds): 1 kHz vs continuous, max relative error %.4e\n",
              vehicle_error(converged, continuous));
  CHECK(final_continuous < 1e-3 * x0.segment<6>(0).norm());
  // At λΔt ≈ 1.2 the fast mode is far from the asymptotic first-order regime (the sampled fast
  // mode decays by |1 − λΔt| ≈ 0.2 per sample, the continuous one by e^−1.2 ≈ 0.3): measured 2.3 %.
  CHECK(vehicle_error(converged, continuous) < 5e-2);
}
