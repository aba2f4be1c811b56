// The integrators: rk4_hold converges to CVODE at fourth order, CVODE's tolerances mean what they
// say (tolerance study, Adams vs BDF), failures come back as statuses, runs are reproducible.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "sim/sim_fixtures.hpp"

using namespace nlhinf;
using namespace nlhinf::test;
using V3 = Vector3<double>;

namespace {

using Mode1Dryden = sim::ClosedLoop<Mode1Law, sim::DrydenGust<double>>;

/// The F-16 of f16_gust_L1750.toml: mode 1, gains 1.1 × bounds, Dryden L_w = 1750 ft, x(0) = 0.
Mode1Dryden f16_gust_loop(Gains gains = Gains::bounds) {
  const Design d = f16_design(gains);
  return make_loop(d, mode1_law, f16_dryden(d, 1750));
}
Mode1Dryden::State zero_state(const Mode1Dryden& loop) {
  return loop.initial_state(V3::Zero(), V3::Zero(), identity_quaternion<double>());
}

/// The 60-s reference: CVODE Adams at rtol 1e-10 (atol 1e-15, far below every component's scale).
const Trajectory<Mode1Dryden>& reference_60s() {
  static const Trajectory<Mode1Dryden> tr = [] {
    const auto loop = f16_gust_loop();
    return simulate(loop, zero_state(loop), cvode_options(sim::Method::adams, 60, 0.01, 0.01, 1e-10, 1e-15));
  }();
  return tr;
}

/// max over time and components of |a_i − b_i| / (rtol max_t|b_i| + atol): the error in units of
/// the tolerance CVODE was given (its local error test uses rtol|x_i| + atol per component).
template <class Loop>
double tolerance_units(const Trajectory<Loop>& a, const Trajectory<Loop>& b, double rtol, double atol) {
  const int n = Loop::size;
  double worst = 0;
  for (int c = 0; c < n; ++c) {
    double scale = 0, error = 0;
    for (std::size_t i = 0; i < a.x.size() && i < b.x.size(); ++i) {
      scale = std::max(scale, std::abs(b.x[i](c)));
      error = std::max(error, std::abs(a.x[i](c) - b.x[i](c)));
    }
    worst = std::max(worst, error / (rtol * scale + atol));
  }
  return worst;
}

}  // namespace

TEST_CASE(
    "rk4_hold converges to CVODE (rtol 1e-10) at fourth order as the substeps double (F-16, Dryden, certified gains)") {
  const auto loop = f16_gust_loop();
  const auto x0 = zero_state(loop);
  const auto reference = simulate(loop, x0, cvode_options(sim::Method::adams, 2, 0.01, 0.01, 1e-10, 1e-15));
  REQUIRE(reference.report.ok());
  double previous = 0;
  for (const int k : {12, 24, 48}) {
    const auto tr = simulate(loop, x0, rk4_options(k, 2, 0.01, 0.01));
    REQUIRE(tr.report.ok());
    const double sigma = block_error(tr, reference, 0, 3), omega = block_error(tr, reference, 3, 3);
    const double error = std::max(sigma, omega);
    WARN("rk4_hold, " << k << " substeps per 0.01 s hold: relative error sigma " << sigma << ", omega " << omega
                      << (previous > 0 ? ", ratio to half the substeps " : "")
                      << (previous > 0 ? previous / error : 0.0));
    if (previous > 0) {
      CHECK(previous / error > 12);  // 2^4 = 16 for a fourth-order method
      CHECK(previous / error < 24);
    }
    previous = error;
  }
}

TEST_CASE(
    "Tolerance study (F-16, Dryden L_w = 1750 ft, 60 s): halving rtol moves the trajectory by less than the tolerance, "
    "Adams and BDF agree, the default rk4_hold is within 1e-6") {
  const auto loop = f16_gust_loop();
  const auto x0 = zero_state(loop);
  const auto& reference = reference_60s();
  REQUIRE(reference.report.ok());
  REQUIRE(reference.x.size() == 6001);
  const double rtol = 1e-7, atol = 1e-9;
  const auto adams = simulate(loop, x0, cvode_options(sim::Method::adams, 60, 0.01, 0.01, rtol, atol));
  const auto adams_half = simulate(loop, x0, cvode_options(sim::Method::adams, 60, 0.01, 0.01, rtol / 2, atol / 2));
  const auto bdf = simulate(loop, x0, cvode_options(sim::Method::bdf, 60, 0.01, 0.01, rtol, atol));
  REQUIRE(adams.report.ok());
  REQUIRE(adams_half.report.ok());
  REQUIRE(bdf.report.ok());
  // The stated tolerance (docs/simulation.md): every component within 30 (rtol max|x_i| + atol)
  // of the exact trajectory over the 60 s (6000 restarts; measured 12-17).
  const double halving = tolerance_units(adams, adams_half, rtol, atol);
  const double adams_error = tolerance_units(adams, reference, rtol, atol);
  const double bdf_error = tolerance_units(bdf, reference, rtol, atol);
  const double adams_bdf = tolerance_units(adams, bdf, rtol, atol);
  WARN("CVODE rtol " << rtol << ", atol " << atol << ", in units of (rtol max|x_i| + atol): halving rtol moves the "
                     << "trajectory by " << halving << "; Adams vs reference " << adams_error << ", BDF vs reference "
                     << bdf_error << ", Adams vs BDF " << adams_bdf << " (steps: Adams "
                     << adams.report.statistics.steps << ", BDF " << bdf.report.statistics.steps << ", reference "
                     << reference.report.statistics.steps << ")");
  CHECK(halving < 30);
  CHECK(adams_error < 30);
  CHECK(bdf_error < 30);
  CHECK(adams_bdf < 30);

  // rk4_hold at its stiffness-chosen 18 substeps (the gust default before exponential_rk4_gust).
  const auto rk4 = simulate(loop, x0, rk4_options(18, 60, 0.01, 0.01));
  REQUIRE(rk4.report.ok());
  const double sigma = block_error(rk4, reference, 0, 3), omega = block_error(rk4, reference, 3, 3);
  WARN("rk4_hold with 18 substeps over 60 s: relative error sigma " << sigma << ", omega " << omega
                                                                    << " vs CVODE rtol 1e-10");
  CHECK(sigma < 1e-6);
  CHECK(omega < 1e-6);
  // CVODE restarts at every hold and keeps cumulative counters.
  const auto& st = reference.report.statistics;
  CHECK(st.holds == 6000);
  CHECK(st.restarts == 5999);
  CHECK(st.steps > 6000);
}

TEST_CASE(
    "Outputs do not change the trajectory: states at common times agree exactly, interior outputs within tolerance") {
  const auto loop = f16_gust_loop();
  const auto x0 = zero_state(loop);
  for (const sim::Method m : {sim::Method::adams, sim::Method::rk4_hold}) {
    sim::SimulationOptions coarse = cvode_options(m, 0.5, 0.01, 0.01, 1e-9, 1e-12);
    coarse.substeps = 18;
    sim::SimulationOptions fine = coarse;
    fine.output_step = 0.002;  // four outputs inside every hold
    const auto a = simulate(loop, x0, coarse), b = simulate(loop, x0, fine);
    REQUIRE(a.report.ok());
    REQUIRE(b.report.ok());
    REQUIRE(b.t.size() == 251);
    for (std::size_t i = 0; i < a.t.size(); ++i) {
      REQUIRE(b.t[5 * i] == a.t[i]);
      INFO((m == sim::Method::adams ? "adams" : "rk4_hold") << " at t = " << a.t[i]);
      CHECK(b.x[5 * i] == a.x[i]);  // the hold-boundary states are bitwise the same
    }
    // Interior outputs (CVODE's interpolant, or an extra RK4 step) against a tighter run.
    sim::SimulationOptions tight = fine;
    tight.cvode.rtol = 1e-11;
    tight.cvode.atol = 1e-15;
    tight.method = sim::Method::adams;
    const auto c = simulate(loop, x0, tight);
    const double sigma = block_error(b, c, 0, 3), omega = block_error(b, c, 3, 3);
    INFO((m == sim::Method::adams ? "adams" : "rk4_hold")
         << ": interior outputs, sigma " << sigma << ", omega " << omega);
    CHECK(sigma < 1e-5);
    CHECK(omega < 1e-5);
  }
}

TEST_CASE("Reproducibility: the same seed gives the same trajectory bit for bit, another seed other gusts") {
  const auto loop = f16_gust_loop();
  const auto x0 = zero_state(loop);
  for (const sim::Method m : {sim::Method::rk4_hold, sim::Method::adams}) {
    const auto o =
        m == sim::Method::rk4_hold ? rk4_options(18, 1, 0.01, 0.01) : cvode_options(m, 1, 0.01, 0.01, 1e-8, 1e-10);
    const auto a = simulate(loop, x0, o, 7), b = simulate(loop, x0, o, 7), c = simulate(loop, x0, o, 8);
    REQUIRE(a.report.ok());
    CHECK(a.x == b.x);
    CHECK(a.x.back().segment<8>(6) != c.x.back().segment<8>(6));  // the gust filter states differ
  }
}

namespace {

/// ẋ = x²: blows up at t = 1/x(0). A minimal System for the failure paths.
struct BlowUp {
  using Scalar = double;
  using State = Vector<double, 1>;
  using Noise = Vector<double, 0>;
  static void normalize_attitude(State&) noexcept {}
  [[nodiscard]] State derivative(const State& x, const Noise&) const noexcept { return State(x(0) * x(0)); }
};

/// ẋ = NaN.
struct NotANumber : BlowUp {
  [[nodiscard]] State derivative(const State&, const Noise&) const noexcept {
    return State(std::numeric_limits<double>::quiet_NaN());
  }
};

template <class System>
sim::SimulationReport run_system(const System& s, sim::SimulationOptions o) {
  typename System::State x(1.0);
  return sim::simulate<false>(
      s, x, o, [] { return typename System::Noise(); }, [](double, const typename System::State&) {});
}

}  // namespace

TEST_CASE(
    "Integrator failures come back as a status with the time reached and CVODE's flag, never an exception or abort") {
  SECTION("step budget (simulation.max_steps = 10)") {
    const auto loop = f16_gust_loop();
    for (const sim::Method m : {sim::Method::adams, sim::Method::bdf, sim::Method::rk4_hold}) {
      sim::SimulationOptions o = cvode_options(m, 60, 0.01, 0.01, 1e-8, 1e-10);
      o.substeps = 18;
      o.cvode.max_steps = 10;
      auto x = zero_state(loop);
      HeldNoiseSource<DrydenFilterd> source(1, 0, loop.gust().filter());
      const auto r = sim::simulate<false>(
          loop, x, o, [&] { return source.next(); }, [](double, const Mode1Dryden::State&) {});
      INFO("time reached " << r.time << ", flag " << r.flag << ", message " << r.message);
      CHECK(r.status == sim::IntegrationStatus::too_many_steps);
      CHECK(r.time > 0);
      CHECK(r.time < 0.02);
      CHECK(r.statistics.steps <= 10);
      CHECK_FALSE(r.message.empty());
      if (m != sim::Method::rk4_hold) CHECK(r.flag == CV_TOO_MUCH_WORK);
    }
  }
  SECTION("a solution that blows up (x' = x^2, x(0) = 1: infinite at t = 1)") {
    for (const sim::Method m : {sim::Method::adams, sim::Method::bdf, sim::Method::rk4_hold}) {
      sim::SimulationOptions o = cvode_options(m, 2, 0.1, 0, 1e-8, 1e-10);
      o.substeps = 10;
      o.cvode.max_steps = 100000;  // CVODE creeps towards the singularity with ever smaller steps
      const auto r = run_system(BlowUp{}, o);
      INFO("method " << int(m) << ": status " << sim::describe(r.status) << ", time " << r.time << ", flag " << r.flag
                     << ", " << r.message);
      CHECK_FALSE(r.ok());
      CHECK(r.time > 0.9);
      CHECK(r.time <= 1.1);  // RK4 overshoots the singularity by a step or two
    }
  }
  SECTION("a right-hand side that is NaN from the start (CVODE: recoverable error, then failure)") {
    for (const sim::Method m : {sim::Method::adams, sim::Method::bdf, sim::Method::rk4_hold}) {
      const auto r = run_system(NotANumber{}, cvode_options(m, 1, 0.1, 0, 1e-8, 1e-10));
      INFO(r.message);
      CHECK_FALSE(r.ok());
      CHECK(r.time == 0);
      if (m != sim::Method::rk4_hold) CHECK(r.flag < 0);
    }
  }
  SECTION("an invalid tolerance is a setup failure") {
    sim::SimulationOptions o = cvode_options(sim::Method::adams, 1, 0.1, 0, -1, 1e-10);
    const auto r = run_system(BlowUp{}, o);
    CHECK(r.status == sim::IntegrationStatus::setup_failure);
    CHECK_FALSE(r.message.empty());
  }
}
