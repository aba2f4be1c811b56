// The closed loop's right-hand side against independent evidence: each mode's own dynamics
// (Eqs. 16, 35), the core's Eq. (14), the gust model's filters and Eq. (56), and the normalized
// metrics against the normalized problem of Sec. VII.B; and the time grid.
#include <catch2/catch.hpp>

#include <cmath>
#include <type_traits>
#include <vector>

#include "nlhinf/core/rigid_body.hpp"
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
      loop.initial_state(rng.vector3<double>(sigma_scale), rng.vector3<double>(rate_scale), rng.quaternion<double>());
  if constexpr (Loop::gust_size > 0)
    x.template segment<Loop::gust_size>(Loop::gust_index) = rng.vector<double, Loop::gust_size>(10);
  return x;
}

/// Relative agreement, tolerance 1e-12: the same formulas regrouped differ by rounding only.
template <class A, class B>
void check_close(const A& a, const B& b, double tolerance = 1e-12) {
  INFO("a = " << a.transpose() << "\nb = " << b.transpose());
  CHECK(relative_error(a, b, 1e-300) <= tolerance);
}

}  // namespace

TEST_CASE(
    "ClosedLoop: the plant is Eq. (14), and each mode's own dynamics (Eqs. 16, 35) with its law and the gust's d") {
  Random rng(14);
  SECTION("mode 1, F-16, Dryden (Eq. 56)") {
    const Design d = f16_design();
    const auto loop = make_loop(d, mode1_law, f16_dryden(d, 1750));
    const auto n = rng.vector<double, 4>(30);
    for (int i = 0; i < 50; ++i) {
      const auto x = random_state(loop, rng, 100, 1);
      const auto f = loop.derivative(x, n);
      const V3 s = x.segment<3>(0), w = x.segment<3>(3);
      const V6 u = loop.law().mode().control(Mode1Law::state(s, w));
      const V6 dist = gust_disturbance(d.body, d.trim, V3(d.trim.velocity + s), V3(d.trim.body_rate + w),
                                       loop.gust().filter().output(x.segment<8>(6)));
      check_close(loop.disturbance(x), dist);
      check_close(f.head<6>(), loop.law().mode().dynamics(Mode1Law::state(s, w), u, dist));  // Eq. (16)
      const auto r = perturbation_dynamics(d.body, d.trim, s, w, V3(u.head<3>() + dist.head<3>()),
                                           V3(u.tail<3>() + dist.tail<3>()));  // Eq. (14)
      check_close(f.segment<3>(0), r.velocity);
      check_close(f.segment<3>(3), r.body_rate);
      check_close(f.segment<8>(6), loop.gust().filter().derivative(x.segment<8>(6), n));  // Eq. (54)
    }
  }
  SECTION("mode 2, F-16, Gauss-Markov force and moment") {
    const Design d = f16_design(Gains::bounds, true);
    const auto loop = make_loop(d, mode2_law, hover_gauss_markov());
    const auto n = rng.vector<double, 6>(30);
    for (int i = 0; i < 50; ++i) {
      const auto x = random_state(loop, rng, 100, 1);
      const auto f = loop.derivative(x, n);
      const Quaternion<double> q = x.segment<4>(6);
      const auto xm = make_attitude_state(V3(x.segment<3>(0)), q, V3(x.segment<3>(3)));
      const V6 dist = x.segment<6>(10);  // the Gauss-Markov outputs ARE the disturbance
      check_close(loop.disturbance(x), dist);
      const auto expected = loop.law().mode().dynamics(xm, loop.law().mode().control(xm), dist);  // Eq. (35)
      check_close(f.segment<3>(0), expected.segment<3>(0));
      check_close(f.segment<3>(3), expected.segment<3>(7));
      check_close(f.segment<3>(7), expected.segment<3>(3));                          // dε/dt
      CHECK(std::abs(f(6) - expected(6)) <= 1e-12 * expected.segment<4>(3).norm());  // dη/dt
    }
  }
  SECTION("hover (both loops) and hover velocity loop alone, Lynx") {
    const Design d = lynx_design();
    const auto both = make_loop(d, hover_law, sim::NoGust<double>());
    const auto alone = make_loop(d, hover_velocity_law, sim::NoGust<double>());
    for (int i = 0; i < 50; ++i) {
      const auto x = random_state(both, rng, 100, 1);
      const auto xm =
          make_attitude_state(V3(x.segment<3>(0)), Quaternion<double>(x.segment<4>(6)), V3(x.segment<3>(3)));
      const auto& mode = both.law().mode();
      const auto expected = mode.dynamics(xm, mode.control(xm), V6::Zero());  // Eq. (35) with Σ0 = 0
      const auto f = both.derivative(x, {});
      check_close(f.segment<3>(0), expected.segment<3>(0));
      check_close(f.segment<3>(3), expected.segment<3>(7));
      // Alone: u_ω = 0, torque-free rate; σ as Eq. (50a) with Eq. (52).
      const auto g = alone.derivative(x, {});
      const V3 s = x.segment<3>(0), w = x.segment<3>(3);
      const auto& loop = alone.law().mode();
      check_close(g.segment<3>(0), loop.dynamics(s, w, loop.control(s), V3::Zero()));
      check_close(g.segment<3>(3), V3(-d.body.inertia_inverse() * cross(w, V3(d.body.inertia() * w))));
      CHECK(alone.control(x).tail<3>().isZero(0));
    }
  }
}

TEST_CASE(
    "ClosedLoop: samples give the mode's E and h1, and the normalized E_bar, h1_bar and z_bar of the normalized "
    "problem (Sec. VII.B, Eq. 58)") {
  Random rng(58);
  const Design d = f16_design(Gains::bounds, true);
  const auto loop = make_loop(d, mode2_law, f16_dryden(d, 500));
  const auto nl = mode2_law(d, true);  // the normalized problem's law
  const Normalizationd& n = d.normalization;
  for (int i = 0; i < 50; ++i) {
    const auto x = random_state(loop, rng, 100, 1);
    const auto s = loop.sample(x);
    const Quaternion<double> q = x.segment<4>(6);
    const V3 sigma = x.segment<3>(0), omega = x.segment<3>(3);
    const auto xm = make_attitude_state(sigma, q, omega);
    CHECK(s.lyapunov == Approx(loop.law().mode().lyapunov(xm)).epsilon(1e-13));
    CHECK(s.h1 == Approx(loop.law().mode().performance(xm)).epsilon(1e-13));
    const auto xb = make_attitude_state(V3(sigma / n.velocity()), q, V3(omega / n.rate()));
    CHECK(s.lyapunov_bar == Approx(nl.mode().lyapunov(xb)).epsilon(1e-12));
    CHECK(s.h1_bar == Approx(nl.mode().performance(xb)).epsilon(1e-12));
    // The integrands: z̄ᵀz̄ = h̄1² + ρu² ūᵀū with ū the normalized law at the normalized state
    // (Eq. 58 keeps the laws unit-free), d̄ = d scaled; per unit t̄ = t U0/r_g.
    const auto f = loop.derivative(x, Vector<double, 4>::Zero());
    const V6 u_bar = nl.mode().control(xb);
    V6 d_bar = loop.disturbance(x);
    d_bar.head<3>() /= n.force();
    d_bar.tail<3>() /= n.moment();
    const double z_bar = nl.mode().performance_squared(xb) + u_bar.squaredNorm();  // ρu = 1
    CHECK(f(18) * n.time() == Approx(loop.law().mode().performance_squared(xm) * n.time()).epsilon(1e-13));
    CHECK(f(19) * n.time() == Approx(nl.mode().performance_squared(xb)).epsilon(1e-12));
    CHECK(f(20) * n.time() == Approx(z_bar).epsilon(1e-12));
    CHECK(f(21) * n.time() == Approx(d_bar.squaredNorm()).epsilon(1e-12));
    CHECK(s.gust.isApprox(loop.gust().filter().output(x.segment<8>(10)), 1e-14));
  }
  // A model without gust velocities reports NaN for them (the CSV leaves gu..gr empty).
  const auto gm = make_loop(d, mode2_law, hover_gauss_markov());
  CHECK(std::isnan(gm.sample(gm.initial_state(V3::Zero(), V3::Zero(), identity_quaternion<double>())).gust(0)));
}

TEST_CASE("ClosedLoop: the open-loop twin has u = 0 and the same gust, E and h1") {
  const Design d = f16_design();
  const auto loop = make_loop(d, mode1_law, f16_dryden(d, 1750));
  const auto twin = loop.uncontrolled();
  Random rng(1);
  const auto x = random_state(loop, rng, 50, 0.5);
  CHECK(twin.control(x).isZero(0));
  CHECK_FALSE(loop.control(x).isZero(0));
  CHECK(twin.disturbance(x) == loop.disturbance(x));
  CHECK(twin.sample(x).lyapunov == loop.sample(x).lyapunov);
  CHECK(twin.sample(x).h1 == loop.sample(x).h1);
}

TEST_CASE("ClosedLoop: re-normalization rescales q to unit norm and leaves everything else alone") {
  const Design d = f16_design(Gains::bounds, true);
  const auto loop = make_loop(d, mode2_law, sim::NoGust<double>());
  auto x = loop.initial_state(V3(1, 2, 3), V3(0.1, 0.2, 0.3), Quaternion<double>(0.5, 0.5, 0.5, 0.5) * 1.01);
  const auto before = x;
  std::decay_t<decltype(loop)>::normalize_attitude(x);
  CHECK(x.segment<4>(6).norm() == Approx(1).epsilon(1e-15));
  CHECK(x.head<6>() == before.head<6>());
  CHECK(x.segment<4>(6).isApprox(before.segment<4>(6) / 1.01, 1e-15));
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
