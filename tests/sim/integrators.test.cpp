// The integrators: rk4_hold converges to CVODE at fourth order, CVODE's tolerances mean what they
// say (tolerance study, Adams vs BDF), failures come back as statuses, runs are reproducible.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>

#include "sim/sim_fixtures.hpp"

using namespace nlhinf;
using namespace nlhinf::test;
using V3 = Vector3<double>;

namespace {

using Mode1Dryden = sim::ClosedLoop<Mode1, sim::DrydenGust<double>>;

/// The F-16 of f16_gust_L1750.toml: mode 1, gains 1.1 × bounds, Dryden L_w = 1750 ft, x(0) = 0.
Mode1Dryden f16_gust_loop(Gains gains = Gains::bounds) {
  const Design d = f16_design(gains);
  return make_loop<Mode1>(d, f16_dryden(d, 1750));
}
Mode1Dryden::State zero_state(const Mode1Dryden& loop) { return loop.trim_state(); }

/// CVODE or rk4_hold, as o.method says (without instantiating the exponential stepper).
template <class Loop>
Trajectory<Loop> cvode_or_rk4(const Loop& loop, const typename Loop::State& x0, const sim::SimulationOptions& o,
                              std::uint64_t seed = 1) {
  return o.method == sim::Method::rk4_hold ? rk4(loop, x0, o, seed) : cvode(loop, x0, o, seed);
}

/// The 60-s reference: CVODE Adams at rtol 1e-10 (atol 1e-15, far below every component's scale).
const Trajectory<Mode1Dryden>& reference_60s() {
  static const Trajectory<Mode1Dryden> tr = [] {
    const auto loop = f16_gust_loop();
    return cvode(loop, zero_state(loop), cvode_options(sim::Method::adams, 60, 0.01, 0.01, 1e-10, 1e-15));
  }();
  return tr;
}

/// Which components tolerance_units compares.
enum class Components { all, without_output_only, output_only };

/// max over time and components of |a_i − b_i| / (rtol max_t|b_i| + atol): the error in units of
/// the tolerance CVODE was given (its local error test uses rtol|x_i| + atol per component), over
/// all components, those but the output-only ones (the attitude of a law that does not read it),
/// or those alone.
template <class Loop>
double tolerance_units(const Trajectory<Loop>& a, const Trajectory<Loop>& b, double rtol, double atol,
                       Components which = Components::all) {
  const int n = Loop::State::RowsAtCompileTime;
  using OutputOnly = sim::detail::output_only<Loop>;  // none for a system without them
  double worst = 0;
  for (int c = 0; c < n; ++c) {
    const bool output_only = c >= OutputOnly::index && c < OutputOnly::index + OutputOnly::size;
    if ((which == Components::output_only && !output_only) || (which == Components::without_output_only && output_only))
      continue;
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
  const auto reference = cvode(loop, x0, cvode_options(sim::Method::adams, 2, 0.01, 0.01, 1e-10, 1e-15));
  REQUIRE(reference.report.ok());
  double previous = 0;
  for (const int k : {12, 24, 48}) {
    const auto tr = rk4(loop, x0, rk4_options(k, 2, 0.01, 0.01));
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
  const auto adams = cvode(loop, x0, cvode_options(sim::Method::adams, 60, 0.01, 0.01, rtol, atol));
  const auto adams_half = cvode(loop, x0, cvode_options(sim::Method::adams, 60, 0.01, 0.01, rtol / 2, atol / 2));
  const auto bdf = cvode(loop, x0, cvode_options(sim::Method::bdf, 60, 0.01, 0.01, rtol, atol));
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
  // The attitude (output-only for mode 1: it does not set the steps while the other states
  // move) is within those bounds too; reported on its own, in the same units.
  WARN("the output-only attitude q, same units: Adams vs reference "
       << tolerance_units(adams, reference, rtol, atol, Components::output_only) << ", BDF vs reference "
       << tolerance_units(bdf, reference, rtol, atol, Components::output_only));

  // rk4_hold at its stiffness-chosen 18 substeps (the gust default before exponential_rk4_gust).
  const auto by_rk4 = rk4(loop, x0, rk4_options(18, 60, 0.01, 0.01));
  REQUIRE(by_rk4.report.ok());
  const double sigma = block_error(by_rk4, reference, 0, 3), omega = block_error(by_rk4, reference, 3, 3);
  WARN("rk4_hold with 18 substeps over 60 s: relative error sigma " << sigma << ", omega " << omega
                                                                    << " vs CVODE rtol 1e-10");
  CHECK(sigma < 1e-6);
  CHECK(omega < 1e-6);
  // CVODE restarts at every hold and keeps cumulative counters.
  const auto& st = reference.report.statistics;
  CHECK(st.segments == 6000);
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
    const auto a = cvode_or_rk4(loop, x0, coarse), b = cvode_or_rk4(loop, x0, fine);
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
    const auto c = cvode(loop, x0, tight);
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
    const auto a = cvode_or_rk4(loop, x0, o, 7), b = cvode_or_rk4(loop, x0, o, 7), c = cvode_or_rk4(loop, x0, o, 8);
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

/// Integrates a System from x(0) = 1 with the stepper of o.method (CVODE or rk4_hold).
template <class System>
sim::SimulationReport run_system(const System& s, const sim::SimulationOptions& o) {
  typename System::State x(1.0);
  const auto noise = [] { return typename System::Noise(); };
  const auto sink = [](double, const typename System::State&) {};
  if (o.method == sim::Method::rk4_hold) {
    sim::FixedStepper<System, sim::Rk4Step<System>> stepper(s, sim::Rk4Step<System>(s), o.substeps, o.cvode.max_steps);
    return sim::integrate(s, x, sim::schedule_of(s, o), stepper, noise, sink);
  }
  sim::CvodeStepper<System> stepper(s, o.cvode,
                                    o.method == sim::Method::bdf ? sim::CvodeMethod::bdf : sim::CvodeMethod::adams);
  return sim::integrate(s, x, sim::schedule_of(s, o), stepper, noise, sink);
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
      const auto r = cvode_or_rk4(loop, zero_state(loop), o).report;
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
  SECTION("an invalid tolerance is a setup failure (CVODE's own check; sim::validate refuses it first)") {
    sim::SimulationOptions o = cvode_options(sim::Method::adams, 1, 0.1, 0, -1, 1e-10);
    CHECK(sim::validate(o) == sim::OptionsProblem::tolerances);
    const auto r = run_system(BlowUp{}, o);
    CHECK(r.status == sim::IntegrationStatus::setup_failure);
    CHECK_FALSE(r.message.empty());
  }
}

namespace {

/// A loop without its output-only attitude rows: what the loop of a law that does not read q was
/// before every loop carried the attitude (σ, ω, the gust filter, the integrals; no other row reads
/// q, so these rows are the loop's own). CVODE sees no output-only states in it: its error test
/// covers every component, as the old code's did.
template <class Loop>
struct WithoutAttitude {
  static constexpr int skip = Loop::output_only_index;
  static constexpr int tail = Loop::size - skip - 4;
  static_assert(Loop::output_only_size == 4, "the attitude of a law that does not read it");
  using Scalar = double;
  using State = Vector<double, Loop::size - 4>;
  using Noise = typename Loop::Noise;
  using GustType = typename Loop::GustType;

  const Loop* loop;

  [[nodiscard]] const GustType& gust() const noexcept { return loop->gust(); }
  static void normalize_attitude(State&) noexcept {}
  [[nodiscard]] static typename Loop::State full(const State& y) noexcept {
    typename Loop::State x;
    x.template head<skip>() = y.template head<skip>();
    x.template segment<4>(skip) = identity_quaternion<double>();
    x.template tail<tail>() = y.template tail<tail>();
    return x;
  }
  [[nodiscard]] static State reduced(const typename Loop::State& x) noexcept {
    State y;
    y.template head<skip>() = x.template head<skip>();
    y.template tail<tail>() = x.template tail<tail>();
    return y;
  }
  [[nodiscard]] State derivative(const State& y, const Noise& n) const noexcept {
    return reduced(loop->derivative(full(y), n));
  }
};

/// The loop's trajectory without its attitude rows, to compare with a WithoutAttitude run.
template <class Loop>
Trajectory<WithoutAttitude<Loop>> without_attitude(const Trajectory<Loop>& tr) {
  Trajectory<WithoutAttitude<Loop>> r;
  r.t = tr.t;
  r.report = tr.report;
  for (const auto& x : tr.x) r.x.push_back(WithoutAttitude<Loop>::reduced(x));
  return r;
}

struct StepComparison {
  long steps_with = 0, steps_without = 0;
  double rhs_with = 0, rhs_without = 0;
  double trajectory = 0;  ///< σ, ω, gust, integrals: with vs without, in tolerance units
  double accuracy = 0;    ///< with q vs a run at rtol 1e-12, same units
  double attitude = 0;    ///< the output-only q vs that run, same units
};

/// The same run with and without the attitude rows, and against `reference` (when none: CVODE
/// Adams at rtol 1e-12, atol 1e-16, far below every compared component).
template <class Loop>
StepComparison compare_steps(const Loop& loop, const typename Loop::State& x0, const sim::SimulationOptions& o,
                             const Trajectory<Loop>* given = nullptr) {
  const auto with = cvode(loop, x0, o);
  const WithoutAttitude<Loop> reduced{&loop};
  const auto without = cvode(reduced, WithoutAttitude<Loop>::reduced(x0), o);
  sim::SimulationOptions tight = o;
  tight.method = sim::Method::adams;
  tight.cvode.rtol = 1e-12;
  tight.cvode.atol = 1e-16;
  const Trajectory<Loop> reference = given != nullptr ? *given : cvode(loop, x0, tight);
  REQUIRE(with.report.ok());
  REQUIRE(without.report.ok());
  REQUIRE(reference.report.ok());
  StepComparison c;
  c.steps_with = with.report.statistics.steps;
  c.steps_without = without.report.statistics.steps;
  c.rhs_with = double(with.report.statistics.rhs_evaluations);
  c.rhs_without = double(without.report.statistics.rhs_evaluations);
  c.trajectory = tolerance_units(without_attitude(with), without, o.cvode.rtol, o.cvode.atol);
  c.accuracy = tolerance_units(with, reference, o.cvode.rtol, o.cvode.atol, Components::without_output_only);
  c.attitude = tolerance_units(with, reference, o.cvode.rtol, o.cvode.atol, Components::output_only);
  return c;
}

}  // namespace

TEST_CASE(
    "CvodeIntegrator: the output-only attitude of a mode-1 loop leaves its steps those of its other states alone "
    "(Adams and BDF), as before the loop carried q") {
  // Mode 1's law reads σ, ω only; its attitude (ClosedLoop::output_only_index/size) is integrated
  // for the outputs. CVODE's error weights rescale the other states so that the WRMS norm is
  // theirs alone, plus q's own share (far below the others' while they set the steps; it keeps q
  // accurate where nothing else moves: the open-loop trim test): the step sequence is that of the
  // loop without q, up to the rounding of the rescaled norm and of BDF's difference-quotient
  // Jacobian (its increments depend on N). The old code (which did not integrate q) took, measured
  // with its binaries:
  //   tests/golden/scenarios/f16_velocity_body_rate_bdf.toml  (nlhinf run): 610 steps, 761 rhs
  //   tests/golden/scenarios/f16_open_loop.toml               (nlhinf run): 43 steps, 60 rhs
  //   the 60-s Dryden run of the tolerance study, rtol 1e-7 (sim_tests): Adams 161963, BDF 202932
  const Design d = f16_design();
  const auto report = [](const char* name, const StepComparison& c, long old_steps) {
    WARN(name << ": steps with q " << c.steps_with << " (rhs " << c.rhs_with << "), without q " << c.steps_without
              << " (rhs " << c.rhs_without << "), old code " << old_steps
              << "; sigma, omega, integrals with vs without q " << c.trajectory << ", vs rtol 1e-12 " << c.accuracy
              << " (units of rtol max|x_i| + atol); q vs rtol 1e-12 " << c.attitude);
    CHECK(std::abs(double(c.steps_with) / double(c.steps_without) - 1) < 0.03);
    CHECK(std::abs(double(c.steps_with) / double(old_steps) - 1) < 0.05);
    CHECK(c.trajectory < 10);  // a few steps apart over 60 s: measured 3.2 (Adams), 4.3 (BDF) units
    CHECK(c.accuracy < 30);
    CHECK(c.attitude < 30);  // q too, held to the tolerance by its own share of the norm
  };
  SECTION("F-16 mode 1 far from the trim (f16_velocity_body_rate_bdf.toml), BDF and Adams") {
    const auto loop = make_loop<Mode1>(d, sim::NoGust<double>());
    const auto x0 = initial(loop, V3(500, -300, 200), V3(0.5, -0.3, 0.2));
    report("mode 1, far, BDF rtol 1e-8",
           compare_steps(loop, x0, cvode_options(sim::Method::bdf, 1, 0.02, 0, 1e-8, 1e-10)), 610);
    // Adams on this stiff loop (fixed-point iteration at the edge of convergence) is chaotic in its
    // step count: measured with and without q, rtol × (1 ± 1e-7 … 1e-1) gives 1600-28000 steps
    // (the old code: 9449 at rtol 1e-8, 1767 at rtol × 0.99999), so only its accuracy is compared.
    const auto adams = compare_steps(loop, x0, cvode_options(sim::Method::adams, 1, 0.02, 0, 1e-8, 1e-10));
    WARN("mode 1, far, Adams rtol 1e-8: steps with q " << adams.steps_with << ", without q " << adams.steps_without
                                                       << " (old code 9449); sigma, omega, integrals vs rtol 1e-12 "
                                                       << adams.accuracy << " units, q " << adams.attitude);
    CHECK(adams.accuracy < 30);
    CHECK(adams.attitude < 30);
  }
  SECTION("F-16 open loop near the trim (f16_open_loop.toml), Adams") {
    const auto loop = make_loop<OpenLoop>(d, sim::NoGust<double>());
    const auto x0 = initial(loop, V3(5, -2, 1), V3(0.02, -0.01, 0.03));
    report("open loop, Adams rtol 1e-8",
           compare_steps(loop, x0, cvode_options(sim::Method::adams, 5, 0.05, 0, 1e-8, 1e-10)), 43);
  }
  SECTION("F-16 mode 1, Dryden L_w = 1750 ft from the trim, 60 s, rtol 1e-7 (the tolerance study), Adams and BDF") {
    // Reference: the 60-s run at rtol 1e-10 (1000 times tighter), shared with the tolerance study.
    const auto loop = f16_gust_loop();
    const auto x0 = zero_state(loop);
    report("mode 1, Dryden, 60 s, Adams rtol 1e-7",
           compare_steps(loop, x0, cvode_options(sim::Method::adams, 60, 0.01, 0.01, 1e-7, 1e-9), &reference_60s()),
           161963);
    report("mode 1, Dryden, 60 s, BDF rtol 1e-7",
           compare_steps(loop, x0, cvode_options(sim::Method::bdf, 60, 0.01, 0.01, 1e-7, 1e-9), &reference_60s()),
           202932);
  }
}
