// The closed loop's right-hand side against independent evidence: each mode's own dynamics
// (Eqs. 16, 35: Eq. 14 with the law's u), the gust model's filters and Eq. (56), the attitude of
// Eq. (34), and the normalized metrics against the normalized problem of Sec. VII.B; the layout
// (every loop integrates the attitude); and the time grid.
#include <catch2/catch.hpp>

#include <cmath>
#include <type_traits>
#include <vector>

#include <Eigen/Geometry>  // Vector3::cross, for formulas written out independently of core

#include "nlhinf/core/rigid_body.hpp"
#include "nlhinf/gust/disturbance.hpp"
#include "sim/sim_fixtures.hpp"

using namespace nlhinf;
using namespace nlhinf::test;
using V3 = Vector3<double>;
using V6 = Vector6<double>;

namespace {

/// A state with random σ, ω, q, gust filter states (integrals at 0).
template <class Loop>
typename Loop::State random_state(const Loop& loop, Random& rng, double sigma_scale, double rate_scale) {
  typename Loop::State x =
      initial(loop, rng.vector3<double>(sigma_scale), rng.vector3<double>(rate_scale), rng.quaternion<double>());
  if constexpr (Loop::gust_size > 0)
    x.template segment<Loop::gust_size>(Loop::gust_index) = rng.vector<double, Loop::gust_size>(10);
  return x;
}

/// Relative agreement to `tolerance`.
template <class A, class B>
void check_close(const A& a, const B& b, double tolerance) {
  INFO("a = " << a.transpose() << "\nb = " << b.transpose());
  CHECK(relative_error(a, b, 1e-300) <= tolerance);
}

/// The same evaluation (PerturbationDynamics, gust_disturbance, quaternion_rate) of the same
/// inputs in the loop and in the mode: equal but for the compiler's freedom to contract or
/// reorder a sum. 1e-13 is ~500 ulps of the result, where the largest term (|Ω×Σ| with |Σ0| =
/// 500 ft/s, |Ω0 × I_M Ω0|) is at most ~10² times the result in these random states.
constexpr double kSameFormula = 1e-13;

/// The loop's ẋ at x: its σ, ω rows are the mode's own Eq. (14) (mode.dynamics with the law's u and
/// the gust model's d), its attitude rows Eq. (34) with Ω = Ω0 + ω, its gust rows the filter's,
/// and its disturbance Eq. (56) (Dryden) or the filter output (Gauss–Markov).
template <class Loop>
void check_rows(const Loop& loop, const typename Loop::State& x, const typename Loop::Noise& n) {
  using Mode = typename Loop::ModeType;
  const auto f = loop.derivative(x, n);
  const Deviationd dev = Loop::deviation(x);
  const typename Mode::State xm = Mode::state(dev);
  const auto& mode = loop.mode();
  const V6 u = mode.control(xm);
  CHECK(loop.control(x) == u);
  V6 dist = V6::Zero();
  using Gust = typename Loop::GustType;
  if constexpr (std::is_same_v<Gust, sim::DrydenGust<double>>) {
    const typename Loop::GustState xg = Loop::gust_state(x);
    dist = gust_disturbance(mode.body(), mode.trim(), V3(mode.trim().velocity + dev.sigma),
                            V3(mode.trim().body_rate + dev.omega), V6(loop.gust().filter().output(xg)));  // Eq. (56)
    check_close(f.template segment<Loop::gust_size>(Loop::gust_index), loop.gust().filter().derivative(xg, n),
                kSameFormula);  // Eq. (54)
  } else if constexpr (std::is_same_v<Gust, sim::GaussMarkovGust<double>>) {
    const typename Loop::GustState xg = Loop::gust_state(x);
    dist = xg;  // the Gauss-Markov outputs ARE the disturbance
    check_close(f.template segment<Loop::gust_size>(Loop::gust_index), loop.gust().filter().derivative(xg, n),
                kSameFormula);
  }
  if (dist.isZero(0)) {
    CHECK(loop.disturbance(x).isZero(0));
  } else {
    check_close(loop.disturbance(x), dist, kSameFormula);
  }
  const auto expected = mode.dynamics(xm, u, dist);    // the mode's Eq. (16) or (35)
  const Deviationd rates = Mode::deviation(expected);  // its σ and ω rows (and q rows, where it has them)
  check_close(V3(f.template segment<3>(Loop::sigma_index)), rates.sigma, kSameFormula);
  check_close(V3(f.template segment<3>(Loop::omega_index)), rates.omega, kSameFormula);
  // Eq. (34) with the total rate, whether or not the mode's own state carries q.
  const Quaternion<double> q = dev.attitude;
  const V3 total = mode.trim().body_rate + dev.omega;
  Quaternion<double> dq;
  dq(0) = -0.5 * q.tail<3>().dot(total);                               // Eq. (34b)
  dq.tail<3>() = 0.5 * (q(0) * total + V3(q.tail<3>()).cross(total));  // Eq. (34a)
  check_close(Quaternion<double>(f.template segment<4>(Loop::attitude_index)), dq, kSameFormula);
  if constexpr (ModeProperties<Mode>::state_size == 10)  // the mode's own q rows (Eq. 35) agree too
    check_close(Quaternion<double>(f.template segment<4>(Loop::attitude_index)), rates.attitude, kSameFormula);
}

}  // namespace

TEST_CASE(
    "ClosedLoop: the plant is Eq. (14), and each mode's own dynamics (Eqs. 16, 35) with its law and the gust's d") {
  // Eq. (14) has one home, PerturbationDynamics (core/rigid_body.hpp), which the loop and every
  // mode's dynamics() call: this checks that the loop feeds it the mode's u and the gust's d, and
  // that its other rows (attitude, gust filter) are Eqs. (34) and (54).
  Random rng(14);
  SECTION("mode 1, F-16, Dryden (Eq. 56)") {
    const Design d = f16_design();
    const auto loop = make_loop<Mode1>(d, f16_dryden(d, 1750));
    const auto n = rng.vector<double, 4>(30);
    for (int i = 0; i < 50; ++i) check_rows(loop, random_state(loop, rng, 100, 1), n);
    // And Eq. (14) through the core's free function, at one state.
    const auto x = random_state(loop, rng, 100, 1);
    const V3 s = x.segment<3>(0), w = x.segment<3>(3);
    const V6 ud = loop.control(x) + loop.disturbance(x);
    const auto r = perturbation_dynamics(d.body, d.trim, s, w, V3(ud.head<3>()), V3(ud.tail<3>()));
    const auto f = loop.derivative(x, n);
    check_close(V3(f.segment<3>(0)), r.velocity, kSameFormula);
    check_close(V3(f.segment<3>(3)), r.body_rate, kSameFormula);
  }
  SECTION("mode 2, F-16, Gauss-Markov force and moment") {
    const Design d = f16_design(Gains::bounds, true);
    const auto loop = make_loop<Mode2>(d, hover_gauss_markov());
    const auto n = rng.vector<double, 6>(30);
    for (int i = 0; i < 50; ++i) check_rows(loop, random_state(loop, rng, 100, 1), n);
  }
  SECTION("hover (both loops) and hover velocity loop alone, Lynx") {
    const Design d = lynx_design();
    const auto both = make_loop<Hover>(d, sim::NoGust<double>());
    const auto alone = make_loop<HoverVelocity>(d, sim::NoGust<double>());
    const auto alone_gm = make_loop<HoverVelocity>(d, hover_gauss_markov());
    const auto n = rng.vector<double, 6>(30);
    for (int i = 0; i < 50; ++i) {
      const auto x = random_state(both, rng, 100, 1);
      check_rows(both, x, {});
      const auto y = initial(alone, V3(x.segment<3>(0)), V3(x.segment<3>(3)), both.attitude(x));
      check_rows(alone, y, {});
      check_rows(alone_gm, random_state(alone_gm, rng, 100, 1), n);
      // Alone: u_ω = 0, torque-free rate; σ as Eq. (50a) with Eq. (52).
      const auto g = alone.derivative(y, {});
      const V3 s = y.segment<3>(0), w = y.segment<3>(3);
      const auto& loop = alone.mode().velocity_loop();
      check_close(V3(g.segment<3>(0)), loop.dynamics(s, w, loop.control(s), V3::Zero()), kSameFormula);
      check_close(V3(g.segment<3>(3)), V3(-d.body.inertia_inverse() * w.cross(V3(d.body.inertia() * w))), 1e-12);
      CHECK(alone.control(y).tail<3>().isZero(0));
    }
  }
  SECTION("open loop, F-16, Dryden: u = 0") {
    const Design d = f16_design();
    const auto loop = make_loop<OpenLoop>(d, f16_dryden(d, 500));
    const auto n = rng.vector<double, 4>(30);
    for (int i = 0; i < 50; ++i) {
      const auto x = random_state(loop, rng, 100, 1);
      CHECK(loop.control(x).isZero(0));
      check_rows(loop, x, n);
    }
  }
}

TEST_CASE("ClosedLoop: every loop integrates the attitude, the states the law feeds back on come first (layout)") {
  // Modes whose law reads q: [σ, ω, q, gust, integrals]; the others: [σ, ω, gust, q, integrals],
  // q outside the linear part (exponential_rk4) and out of CVODE's error test (output-only).
  using M1D = sim::ClosedLoop<Mode1, sim::DrydenGust<double>>;
  using M2D = sim::ClosedLoop<Mode2, sim::DrydenGust<double>>;
  using HGM = sim::ClosedLoop<Hover, sim::GaussMarkovGust<double>>;
  using HVN = sim::ClosedLoop<HoverVelocity, sim::NoGust<double>>;
  using OLD = sim::ClosedLoop<OpenLoop, sim::DrydenGust<double>>;
  STATIC_REQUIRE(M1D::gust_index == 6);
  STATIC_REQUIRE(M1D::linear_size == 14);
  STATIC_REQUIRE(M1D::attitude_index == 14);
  STATIC_REQUIRE(M1D::quadrature_index == 18);
  STATIC_REQUIRE(M1D::size == 22);
  STATIC_REQUIRE(M1D::output_only_index == 14);
  STATIC_REQUIRE(M1D::output_only_size == 4);
  STATIC_REQUIRE(M2D::attitude_index == 6);
  STATIC_REQUIRE(M2D::gust_index == 10);
  STATIC_REQUIRE(M2D::linear_size == 18);
  STATIC_REQUIRE(M2D::quadrature_index == 18);
  STATIC_REQUIRE(M2D::size == 22);
  STATIC_REQUIRE(M2D::output_only_size == 0);
  STATIC_REQUIRE(HGM::linear_size == 16);
  STATIC_REQUIRE(HGM::size == 20);
  STATIC_REQUIRE(HVN::attitude_index == 6);
  STATIC_REQUIRE(HVN::linear_size == 6);
  STATIC_REQUIRE(HVN::quadrature_index == 10);
  STATIC_REQUIRE(HVN::output_only_size == 4);
  STATIC_REQUIRE(OLD::attitude_index == 14);
  STATIC_REQUIRE(OLD::output_only_size == 4);
  // initial_state puts each part where the layout says, trim_state is the identity attitude.
  const Design d = f16_design();
  const auto loop = make_loop<Mode1>(d, f16_dryden(d, 1750));
  const Quaternion<double> q(0.5, -0.5, 0.5, 0.5);
  const auto x = initial(loop, V3(1, 2, 3), V3(0.1, 0.2, 0.3), q);
  CHECK(x.segment<3>(0) == V3(1, 2, 3));
  CHECK(x.segment<3>(3) == V3(0.1, 0.2, 0.3));
  CHECK(x.segment<8>(6).isZero(0));
  CHECK(x.segment<4>(14) == q);
  CHECK(x.segment<4>(18).isZero(0));
  CHECK(M1D::attitude(x) == q);
  CHECK(M1D::deviation(x).attitude == q);
  CHECK(loop.trim_state().segment<4>(14) == identity_quaternion<double>());
  CHECK(loop.trim_state().norm() == 1);
}

TEST_CASE(
    "ClosedLoop: samples give the mode's E and h1, and the normalized E_bar, h1_bar and z_bar of the normalized "
    "problem (Sec. VII.B, Eq. 58)") {
  Random rng(58);
  const Design d = f16_design(Gains::bounds, true);
  using Loop = sim::ClosedLoop<Mode2, sim::DrydenGust<double>>;
  const auto loop = make_loop<Mode2>(d, f16_dryden(d, 500));
  const auto nl = make_mode<Mode2>(d, true);  // the normalized problem's mode
  const Normalizationd& n = d.normalization;
  // The loop's own normalized mode is that one (its barred gains come back from the physical ones:
  // a multiplication and a division, each correctly rounded).
  CHECK(loop.normalized_mode().gains().c_sigma == Approx(d.barred.c_sigma).epsilon(1e-15));
  CHECK(loop.normalized_mode().gains().c_omega == Approx(d.barred.c_omega).epsilon(1e-15));
  CHECK(loop.normalized_mode().gains().c_omega_eps == Approx(d.barred.c_omega_eps).epsilon(1e-15));
  constexpr int qi = Loop::quadrature_index;
  for (int i = 0; i < 50; ++i) {
    const auto x = random_state(loop, rng, 100, 1);
    const auto s = loop.sample(x);
    const Quaternion<double> q = Loop::attitude(x);
    const V3 sigma = x.segment<3>(0), omega = x.segment<3>(3);
    const auto xm = Mode2::state(Deviationd{sigma, omega, q});
    CHECK(s.lyapunov == Approx(loop.mode().lyapunov(xm)).epsilon(1e-13));
    CHECK(s.h1 == Approx(loop.mode().performance(xm).h1()).epsilon(1e-13));
    const auto xb = Mode2::state(Deviationd{V3(sigma / n.velocity()), V3(omega / n.rate()), q});
    CHECK(s.lyapunov_bar == Approx(nl.lyapunov(xb)).epsilon(1e-12));
    CHECK(s.h1_bar == Approx(nl.performance(xb).h1()).epsilon(1e-12));
    const auto p = loop.performance(x);  // what the metrics read
    CHECK(p.h1 == s.h1);
    CHECK(p.h1_bar == s.h1_bar);
    // The integrands: z̄ᵀz̄ = h̄1² + ρu² ūᵀū with ū the normalized law at the normalized state
    // (Eq. 58 keeps the laws unit-free), d̄ = d scaled; per unit t̄ = t U0/r_g.
    const auto f = loop.derivative(x, Vector<double, 4>::Zero());
    const V6 u_bar = nl.control(xb);
    V6 d_bar = loop.disturbance(x);
    d_bar.head<3>() /= n.force();
    d_bar.tail<3>() /= n.moment();
    const double z_bar = nl.performance(xb).squared() + u_bar.squaredNorm();  // ρu = 1
    CHECK(f(qi + 0) * n.time() == Approx(loop.mode().performance(xm).squared() * n.time()).epsilon(1e-13));
    CHECK(f(qi + 1) * n.time() == Approx(nl.performance(xb).squared()).epsilon(1e-12));
    CHECK(f(qi + 2) * n.time() == Approx(z_bar).epsilon(1e-12));
    CHECK(f(qi + 3) * n.time() == Approx(d_bar.squaredNorm()).epsilon(1e-12));
    CHECK(s.gust.isApprox(loop.gust().filter().output(x.segment<8>(Loop::gust_index)), 1e-14));
  }
  // A model without gust velocities reports NaN for them (the CSV leaves gu..gr empty).
  const auto gm = make_loop<Mode2>(d, hover_gauss_markov());
  CHECK(std::isnan(gm.sample(gm.trim_state()).gust(0)));
}

TEST_CASE("ClosedLoop: the open-loop twin has u = 0 and the same gust, E and h1") {
  const Design d = f16_design();
  const auto loop = make_loop<Mode1>(d, f16_dryden(d, 1750));
  const auto twin = loop.uncontrolled();
  Random rng(1);
  const auto x = random_state(loop, rng, 50, 0.5);
  CHECK(twin.control(x).isZero(0));
  CHECK_FALSE(loop.control(x).isZero(0));
  CHECK(loop.controlled());
  CHECK_FALSE(twin.controlled());
  CHECK(twin.disturbance(x) == loop.disturbance(x));
  CHECK(twin.sample(x).lyapunov == loop.sample(x).lyapunov);
  CHECK(twin.sample(x).h1 == loop.sample(x).h1);
}

TEST_CASE("ClosedLoop: re-normalization rescales q to unit norm and leaves everything else alone") {
  const Design d = f16_design(Gains::bounds, true);
  const auto loop = make_loop<Mode2>(d, sim::NoGust<double>());
  using Loop = std::decay_t<decltype(loop)>;
  auto x = initial(loop, V3(1, 2, 3), V3(0.1, 0.2, 0.3), Quaternion<double>(0.5, 0.5, 0.5, 0.5) * 1.01);
  const auto before = x;
  Loop::normalize_attitude(x);
  CHECK(x.segment<4>(6).norm() == Approx(1).epsilon(1e-15));
  CHECK(x.head<6>() == before.head<6>());
  CHECK(x.segment<4>(6).isApprox(before.segment<4>(6) / 1.01, 1e-15));
  CHECK(x.tail<4>() == before.tail<4>());
  // Mode 1: q after the gust states, the same rescaling.
  const Design d1 = f16_design();
  const auto loop1 = make_loop<Mode1>(d1, f16_dryden(d1, 1750));
  using Loop1 = std::decay_t<decltype(loop1)>;
  auto y = initial(loop1, V3(1, 2, 3), V3(0.1, 0.2, 0.3), Quaternion<double>(0.5, 0.5, 0.5, 0.5) * 0.99);
  y.segment<8>(6).setConstant(0.25);
  const auto y0 = y;
  Loop1::normalize_attitude(y);
  CHECK(Loop1::attitude(y).norm() == Approx(1).epsilon(1e-15));
  CHECK(y.head<14>() == y0.head<14>());
  CHECK(y.tail<4>() == y0.tail<4>());
  // A zero quaternion is left alone (no NaN).
  auto z = initial(loop1, V3(1, 2, 3), V3::Zero(), Quaternion<double>::Zero());
  Loop1::normalize_attitude(z);
  CHECK(Loop1::attitude(z).isZero(0));
}

TEST_CASE("TimeGrid: decimal steps give the decimal times (3 x 0.1 prints as 0.3) and exact counts") {
  CHECK(sim::TimeGrid(0.1).at(3) == 0.3);
  CHECK(3 * 0.1 != 0.3);  // why the grid exists: 0.30000000000000004
  const sim::TimeGrid grid(0.01);
  CHECK(grid.decimal());
  CHECK(grid.at(7) == 0.07);
  CHECK(grid.at(6000) == 60.0);
  CHECK(grid.count_to(60.0) == 6000);
  CHECK(grid.count_to(60.004) == 6000);
  CHECK(grid.count_to(0.0) == 0);
  CHECK(sim::TimeGrid(0.25).at(3) == 0.75);
  const sim::TimeGrid odd(1.0 / 3.0);
  CHECK_FALSE(odd.decimal());
  CHECK(odd.count_to(1.0) == 3);  // 3 × (1/3) lands on 1 within the slack
  // Output times: the grid up to T, then T itself when it is not on the grid.
  CHECK(sim::output_times(0.05, 0.01) == std::vector<double>{0.01, 0.02, 0.03, 0.04, 0.05});
  CHECK(sim::output_times(0.025, 0.01) == std::vector<double>{0.01, 0.02, 0.025});
}
