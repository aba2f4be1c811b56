// Closed-loop trajectories against what the paper proves about them: exact decay laws (Secs. IV,
// VI.B), the torque-free attitude of Fig. 7, monotone Lyapunov functions (Lemma 1, Fig. 6) and the
// dissipation inequality behind the L2-gain bound (Theorem 1, Lemma 1; Figs. 4-5).
#include <catch2/catch.hpp>

#include <cmath>
#include <type_traits>

#include <Eigen/Geometry>  // Vector3::cross, for formulas written out independently of core

#include "sim/sim_fixtures.hpp"

using namespace nlhinf;
using namespace nlhinf::test;
using V3 = Vector3<double>;

namespace {

/// The exact decay rate Cσ/(ρu² m_s) of ‖σ‖ when ω does not enter ‖σ‖.
double decay_rate(const Design& d) { return d.physical.c_sigma / (d.weights.rho_u * d.weights.rho_u * d.body.mass()); }

}  // namespace

TEST_CASE(
    "Lynx hover velocity loop alone (Fig. 7): |sigma(t)| = |sigma(0)| exp(-C_sigma t/(rho_u^2 m)) to integrator "
    "tolerance") {
  // Eq. (50a) with u_σ of Eq. (52) and d = 0: d‖σ‖²/dt = 2σᵀ(−S(ω)σ − Cσσ/(ρu² m)) = −2Cσ‖σ‖²/(ρu² m),
  // since σᵀS(ω)σ = 0 (Eq. 8e) whatever the (uncontrolled) ω does: an exact solution.
  const Design d = lynx_design();
  const auto loop = make_loop<HoverVelocity>(d, sim::NoGust<double>());
  const auto x0 = initial(loop, V3(100, 100, 100), V3(0.1, 0.1, 0.1));  // Fig. 7
  // rtol 1e-10 per step; atol far below the smallest |σ| compared (1e-3 ft/s).
  const auto tr = cvode(loop, x0, cvode_options(sim::Method::adams, 0.1, 0.001, 0, 1e-10, 1e-16));
  REQUIRE(tr.report.ok());
  const double rate = decay_rate(d);
  double worst = 0;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    const double exact = x0.head<3>().norm() * std::exp(-rate * tr.t[i]);
    worst = std::max(worst, std::abs(tr.x[i].head<3>().norm() / exact - 1));
  }
  INFO("decay rate " << rate << " /s, |sigma(0.1 s)| = " << tr.x.back().head<3>().norm() << " ft/s");
  WARN("Lynx velocity-only decay law: max relative error of |sigma(t)| = " << worst);
  CHECK(worst < 1e-8);  // ~1000 steps at rtol 1e-10
}

TEST_CASE(
    "Fig. 7: the uncontrolled attitude is torque-free, so rotational energy and |I_M Omega| are conserved (and |q| "
    "stays 1)") {
  // u_ω = 0, d = 0, Ω0 = 0: I_M dΩ/dt = −Ω × I_M Ω, whose integrals are ½ΩᵀI_MΩ and ‖I_M Ω‖; the
  // attitude q follows Eq. (34) and is never re-normalized in a CVODE run without holds.
  const Design d = lynx_design();
  const auto loop = make_loop<HoverVelocity>(d, sim::NoGust<double>());
  using Loop = std::decay_t<decltype(loop)>;
  const auto x0 = initial(loop, V3(100, 100, 100), V3(0.1, 0.1, 0.1));
  const auto tr = cvode(loop, x0, cvode_options(sim::Method::adams, 20.0, 0.01, 0, 1e-10, 1e-14));
  REQUIRE(tr.report.ok());
  const Matrix3<double>& im = d.body.inertia();
  const V3 w0 = x0.segment<3>(3);
  const double energy0 = 0.5 * w0.dot(im * w0), momentum0 = (im * w0).norm();
  double energy_error = 0, momentum_error = 0, drift = 0, angle = 0;
  for (const auto& x : tr.x) {
    const V3 w = x.segment<3>(3);
    energy_error = std::max(energy_error, std::abs(0.5 * w.dot(im * w) / energy0 - 1));
    momentum_error = std::max(momentum_error, std::abs((im * w).norm() / momentum0 - 1));
    drift = std::max(drift, std::abs(Loop::attitude(x).norm() - 1));
    angle = std::max(angle, geodesic_distance(Loop::attitude(x)));
  }
  WARN("torque-free Lynx over 20 s: energy error " << energy_error << ", |I_M Omega| error " << momentum_error
                                                   << ", max | |q| - 1 | " << drift << ", max attitude angle "
                                                   << angle * 180 / 3.141592653589793 << " deg");
  CHECK(energy_error < 1e-8);
  CHECK(momentum_error < 1e-8);
  CHECK(drift < 1e-8);
  CHECK(angle > 1.0);  // the uncontrolled attitude wanders off (the paper's "divergent" attitude loop)
  CHECK(tr.x.back().head<3>().norm() < 1e-6);  // while the velocity loop has converged
}

TEST_CASE(
    "Mode 1 (Eq. 31) with omega(0) = 0: omega stays exactly 0 and |sigma| decays as exp(-C_sigma t/(rho_u^2 m)) "
    "(F-16)") {
  // With ω = 0 and d = 0, Eq. (14b) gives dω/dt = 0 (u_ω = 0), and Eq. (14a) is
  // dσ/dt = −S(Ω0)σ − Cσσ/(ρu² m): a rotation (‖σ‖ unchanged) times the decay.
  for (const Gains gains : {Gains::bounds, Gains::paper}) {
    const Design d = f16_design(gains);
    const auto loop = make_loop<Mode1>(d, sim::NoGust<double>());
    const auto x0 = initial(loop, V3(100, -50, 30), V3::Zero());
    const double rate = decay_rate(d);
    const double duration = 10 / rate;  // ten time constants
    const auto tr = cvode(loop, x0, cvode_options(sim::Method::adams, duration, duration / 200, 0, 1e-10, 1e-16));
    REQUIRE(tr.report.ok());
    double worst = 0, omega = 0;
    for (std::size_t i = 0; i < tr.t.size(); ++i) {
      const double exact = x0.head<3>().norm() * std::exp(-rate * tr.t[i]);
      worst = std::max(worst, std::abs(tr.x[i].head<3>().norm() / exact - 1));
      omega = std::max(omega, tr.x[i].segment<3>(3).cwiseAbs().maxCoeff());
    }
    WARN("F-16 mode 1 (" << (gains == Gains::bounds ? "bounds" : "paper") << " gains), decay rate " << rate
                         << " /s: max relative error of |sigma(t)| = " << worst);
    CHECK(omega == 0);
    CHECK(worst < 1e-8);
  }
}

namespace {

/// Far initial conditions of Fig. 6: |σ| up to 1000 ft/s, |ω| up to 2 rad/s, any attitude.
template <class Loop>
std::vector<typename Loop::State> far_initial_conditions(const Loop& loop, std::uint64_t seed, int count) {
  Random rng(seed);
  std::vector<typename Loop::State> xs;
  for (int i = 0; i < count; ++i) {
    const V3 sigma = rng.vector3<double>(1) * 1000 * rng.uniform(0.2, 1.0);
    const V3 omega = rng.vector3<double>(1) * 2 * rng.uniform(0.0, 1.0);
    xs.push_back(initial(loop, sigma, omega, rng.quaternion<double>()));
  }
  return xs;
}

/// Runs each initial condition without disturbance and checks that E (physical) and Ē (normalized)
/// never increase between output times, beyond the integration error.
template <class Loop>
void check_lyapunov_decreases(const Loop& loop, const char* name, double duration) {
  const auto xs = far_initial_conditions(loop, 6, 20);
  int runs = 0;
  for (const auto& x0 : xs) {
    const auto tr = cvode(loop, x0, cvode_options(sim::Method::bdf, duration, duration / 400, 0, 1e-9, 1e-12));
    REQUIRE(tr.report.ok());
    const auto first = loop.sample(tr.x.front());
    double e_prev = first.lyapunov, eb_prev = first.lyapunov_bar;
    double worst = -1, worst_bar = -1;  // largest relative increase seen (negative: it only decreased)
    for (std::size_t i = 1; i < tr.x.size(); ++i) {
      const auto s = loop.sample(tr.x[i]);
      worst = std::max(worst, (s.lyapunov - e_prev) / first.lyapunov);
      worst_bar = std::max(worst_bar, (s.lyapunov_bar - eb_prev) / first.lyapunov_bar);
      e_prev = s.lyapunov;
      eb_prev = s.lyapunov_bar;
    }
    const auto last = loop.sample(tr.x.back());
    INFO(name << ", run " << runs << ": E(0) = " << first.lyapunov << ", E(T) = " << last.lyapunov
              << ", largest relative increase of E " << worst << ", of E_bar " << worst_bar);
    CHECK(worst_bar <= 1e-9);  // the certified function (normalized problem): never increases
    CHECK(worst <= 1e-9);      // the physical one too, along these trajectories
    CHECK(last.lyapunov_bar < 1e-6 * first.lyapunov_bar);  // and the loop converges (asymptotic stability)
    ++runs;
  }
  CHECK(runs == 20);
}

}  // namespace

TEST_CASE(
    "Lemma 1, Fig. 6: the Lyapunov function decreases monotonically from 20 far initial conditions, every mode (gains "
    "1.1 x bounds, d = 0)") {
  SECTION("mode 1, F-16, Eq. (25)") {
    check_lyapunov_decreases(make_loop<Mode1>(f16_design(), sim::NoGust<double>()), "mode 1", 1.0);
  }
  SECTION("mode 2, F-16, Eq. (39) corrected (ERRATA 1)") {
    check_lyapunov_decreases(make_loop<Mode2>(f16_design(Gains::bounds, true), sim::NoGust<double>()), "mode 2", 2.0);
  }
  SECTION("hover, Lynx, Eqs. (47) + (51)") {
    check_lyapunov_decreases(make_loop<Hover>(lynx_design(), sim::NoGust<double>()), "hover", 2.0);
  }
  SECTION("hover velocity loop alone, Lynx, Eq. (51)") {
    check_lyapunov_decreases(make_loop<HoverVelocity>(lynx_design(), sim::NoGust<double>()), "hover velocity", 0.5);
  }
}

namespace {

struct Dissipation {
  double worst_margin;  ///< max over t of [Ē + ½∫z̄ᵀz̄ − ½γ²∫d̄ᵀd̄] / (½γ²∫d̄ᵀd̄) (< 0: the inequality holds)
  double l2_gain;  ///< sqrt(∫z̄ᵀz̄ / ∫d̄ᵀd̄) at the end
};

template <class Loop>
Dissipation dissipation(const Loop& loop, const sim::SimulationOptions& o, std::uint64_t seed) {
  const auto x0 = loop.trim_state();  // x(0) = 0
  const auto tr = rk4(loop, x0, o, seed);
  REQUIRE(tr.report.ok());
  const double gamma = loop.mode().weights().gamma;
  Dissipation r{-1e300, 0};
  for (std::size_t i = 1; i < tr.x.size(); ++i) {
    const auto s = loop.sample(tr.x[i]);
    const double supply = 0.5 * gamma * gamma * s.integrals(3);
    if (supply <= 0) continue;
    r.worst_margin = std::max(r.worst_margin, (s.lyapunov_bar + 0.5 * s.integrals(2) - supply) / supply);
  }
  const auto end = loop.sample(tr.x.back());
  r.l2_gain = std::sqrt(end.integrals(2) / end.integrals(3));
  return r;
}

}  // namespace

TEST_CASE(
    "Theorem 1 / Lemma 1: E(x(t)) + 1/2 int z'z <= 1/2 gamma^2 int d'd at every output time under Dryden gusts from "
    "x(0) = 0 (normalized units), so the L2 gain < gamma") {
  // With the certificate negative definite, dĒ/dt̄ ≤ −½z̄ᵀz̄ + ½γ²d̄ᵀd̄ for every disturbance (the
  // completion of squares in Lemma 1's proof), whatever d is; integrated from Ē(0) = 0.
  const Design d = f16_design();
  for (const double length : {100.0, 500.0, 1750.0}) {
    for (const std::uint64_t seed : {1u, 2u}) {
      const auto loop = make_loop<Mode1>(d, f16_dryden(d, length));
      const auto r = dissipation(loop, rk4_options(18, 10.0, 0.01, 0.01), seed);
      WARN("mode 1, bounds gains, L_w = " << length << " ft, seed " << seed << ": empirical L2 gain " << r.l2_gain
                                          << " (gamma = 2), worst relative dissipation margin " << r.worst_margin);
      CHECK(r.worst_margin < 0);
      CHECK(r.l2_gain < d.weights.gamma);
    }
  }
  SECTION("mode 2 (certificate of Eq. 42, an upper bound of the HJPDI)") {
    const Design d2 = f16_design(Gains::bounds, true);
    const auto loop = make_loop<Mode2>(d2, f16_dryden(d2, 1750.0));
    const auto r = dissipation(loop, rk4_options(40, 10.0, 0.01, 0.01), 3);
    WARN("mode 2, bounds gains, L_w = 1750 ft: empirical L2 gain " << r.l2_gain << ", worst margin " << r.worst_margin);
    CHECK(r.worst_margin < 0);
    CHECK(r.l2_gain < d2.weights.gamma);
  }
}

TEST_CASE(
    "Sec. VII.D: the empirical L2 gain of the paper's printed gains (they violate the bounds: nothing is guaranteed), "
    "reported") {
  const Design d = f16_design(Gains::paper);
  for (const double length : {100.0, 500.0, 1750.0}) {
    const auto loop = make_loop<Mode1>(d, f16_dryden(d, length));
    const auto r = dissipation(loop, rk4_options(4, 10.0, 0.01, 0.01), 1);
    WARN("mode 1, PRINTED gains (C_sigma_bar = 0.0356, C_omega_bar = 0.0281), L_w = "
         << length << " ft: empirical L2 gain " << r.l2_gain << " (gamma = 2; the paper's Fig. 5 shows < 0.925), "
         << "worst relative dissipation margin " << r.worst_margin);
    CHECK(std::isfinite(r.l2_gain));
  }
}

TEST_CASE(
    "Attitude re-normalization: q is rescaled at every hold boundary only, so |q| - 1 stays within one hold's "
    "integration error") {
  // Eq. (34) keeps ‖q‖ = 1 exactly; an integrator drifts it by its local error. With holds (a
  // gust, or rk4_hold) q is re-normalized at every boundary; a CVODE run without holds never is.
  const Design d = f16_design(Gains::bounds, true);
  const auto gusty = make_loop<Mode2>(d, f16_dryden(d, 1750.0));
  const Quaternion<double> q0 = quaternion_from_euler(Euler321<double>{0.5, 0.2, -0.3});
  const auto x0 = initial(gusty, V3(50, -20, 10), V3(0.2, -0.1, 0.1), q0);
  double drift_holds = 0;
  for (const auto& x : rk4(gusty, x0, rk4_options(40, 2.0, 0.01, 0.01)).x)
    drift_holds = std::max(drift_holds, std::abs(x.segment<4>(6).norm() - 1));
  const auto calm = make_loop<Mode2>(d, sim::NoGust<double>());
  const auto y0 = initial(calm, V3(50, -20, 10), V3(0.2, -0.1, 0.1), q0);
  double drift_free = 0;
  for (const auto& x : cvode(calm, y0, cvode_options(sim::Method::bdf, 2.0, 0.01, 0, 1e-8, 1e-10)).x)
    drift_free = std::max(drift_free, std::abs(x.segment<4>(6).norm() - 1));
  WARN("max | |q| - 1 |: rk4_hold with re-normalization every 0.01 s hold "
       << drift_holds << ", CVODE BDF rtol 1e-8 without holds " << drift_free);
  CHECK(drift_holds < 1e-7);  // one hold's drift at most (the outputs precede the re-normalization)
  CHECK(drift_free < 1e-7);   // a few rtol over the whole run
}

namespace {

/// q0 ⊗ exp(Ω t/2) = q0 ⊗ [cos(|Ω|t/2); sin(|Ω|t/2) Ω/|Ω|]: Eq. (34) for a constant body rate Ω.
Quaternion<double> constant_rate_attitude(const Quaternion<double>& q0, const V3& rate, double t) {
  const double angle = rate.norm() * t / 2;
  const V3 axis = rate.normalized();
  const double c = std::cos(angle), s = std::sin(angle);
  const V3 e0 = q0.tail<3>();
  Quaternion<double> q;
  q(0) = q0(0) * c - s * e0.dot(axis);
  q.tail<3>() = q0(0) * s * axis + c * e0 + s * e0.cross(axis);
  return q;
}

/// Eq. (34), written out here (not core's quaternion_rate): dη/dt = −½ εᵀΩ, dε/dt = ½ (η Ω + ε × Ω).
Quaternion<double> eq34(const Quaternion<double>& q, const V3& rate) {
  const V3 e = q.tail<3>();
  Quaternion<double> dq;
  dq(0) = -0.5 * e.dot(rate);
  dq.tail<3>() = 0.5 * (q(0) * rate + e.cross(rate));
  return dq;
}

/// max over the outputs of ‖q(t) − expected(t)‖.
template <class Loop, class F>
double attitude_error(const Trajectory<Loop>& tr, F&& expected) {
  double worst = 0;
  for (std::size_t i = 0; i < tr.x.size(); ++i)
    worst = std::max(worst, (Loop::attitude(tr.x[i]) - expected(tr.t[i])).norm());
  return worst;
}

}  // namespace

TEST_CASE("open_loop integrates the attitude: a tumbling body's quaternion follows Eq. (34) with the total rate") {
  const Design d = f16_design();
  const Quaternion<double> q0 = quaternion_from_euler(Euler321<double>{0.4, -0.3, 1.2});
  SECTION("torque-free F-16 tumbling (trim at rest): q(t) is Eq. (34) driven by the loop's own Omega(t)") {
    // Σ0 = Ω0 = 0, u = d = 0, ω(0) off every principal axis: Euler's equations make Ω(t) wander
    // (|Ω| ≈ 1 rad/s), and q must follow it. Reference: RK4 on Eq. (34) with steps h = 1 ms and
    // Ω at t, t + h/2, t + h read from the loop's own outputs every 0.5 ms (RK4's local error
    // (h|Ω|)^5/120 ≈ 1e-17); and the inertial angular momentum Πᵀ I_M Ω, constant without torque.
    const auto mode = OpenLoop::create(d.body, Trim<double>{}, d.weights).value();
    const sim::ClosedLoop<OpenLoop, sim::NoGust<double>> loop(mode, d.normalization, sim::NoGust<double>());
    using Loop = std::decay_t<decltype(loop)>;
    const auto x0 = initial(loop, V3::Zero(), V3(0.6, -0.4, 0.8), q0);
    REQUIRE(Loop::attitude(x0) == q0);
    const auto check = [&](const Trajectory<Loop>& tr, const char* name, double bound) {
      REQUIRE(tr.report.ok());
      REQUIRE(tr.x.size() == 20001);
      Quaternion<double> q = q0;
      double worst = 0;
      for (std::size_t k = 0; k + 2 < tr.x.size(); k += 2) {
        const double h = tr.t[k + 2] - tr.t[k];
        const V3 w0 = Loop::deviation(tr.x[k]).omega, w1 = Loop::deviation(tr.x[k + 1]).omega,
                 w2 = Loop::deviation(tr.x[k + 2]).omega;
        const Quaternion<double> k1 = eq34(q, w0), k2 = eq34(Quaternion<double>(q + h / 2 * k1), w1),
                                 k3 = eq34(Quaternion<double>(q + h / 2 * k2), w1),
                                 k4 = eq34(Quaternion<double>(q + h * k3), w2);
        q += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        worst = std::max(worst, (Loop::attitude(tr.x[k + 2]) - q).norm());
      }
      const Matrix3<double>& im = d.body.inertia();
      const auto momentum = [&](const Loop::State& x) {
        return V3(direction_cosine_matrix(Loop::attitude(x)).transpose() * (im * Loop::deviation(x).omega));
      };
      const V3 h0 = momentum(tr.x.front());
      double drift = 0;
      for (const auto& x : tr.x) drift = std::max(drift, (momentum(x) - h0).norm() / h0.norm());
      WARN("open loop, torque-free tumbling F-16, " << name << ", 10 s: max |q - q_ref| " << worst
                                                    << ", inertial angular momentum drift " << drift);
      CHECK(worst < bound);
      CHECK(drift < bound);
    };
    check(cvode(loop, x0, cvode_options(sim::Method::adams, 10, 0.0005, 0, 1e-10, 1e-14)), "CVODE Adams rtol 1e-10",
          1e-7);
    check(rk4(loop, x0, rk4_options(1, 10, 0.0005, 0)), "rk4_hold, 0.5 ms steps", 1e-10);
  }
  SECTION("at the F-16 trim (omega = 0, Omega = Omega0): q(t) = q0 exp(Omega0 t/2), the closed form") {
    // Ω0 = [0.1, 0.1, 0.1] rad/s alone turns the attitude: the total rate, not the deviation ω.
    const auto loop = make_loop<OpenLoop>(d, sim::NoGust<double>());
    const auto x0 = initial(loop, V3::Zero(), V3::Zero(), q0);
    const auto exact = [&](double t) { return constant_rate_attitude(q0, d.trim.body_rate, t); };
    const auto by_rk4 = rk4(loop, x0, rk4_options(4, 20, 0.01, 0));
    REQUIRE(by_rk4.report.ok());
    const double rk4_error = attitude_error(by_rk4, exact);
    const auto by_cvode = cvode(loop, x0, cvode_options(sim::Method::adams, 20, 0.01, 0, 1e-10, 1e-14));
    REQUIRE(by_cvode.report.ok());
    const double cvode_error = attitude_error(by_cvode, exact);
    WARN("open loop at the F-16 trim, 20 s (3.5 rad turned): max |q - q0 exp(Omega0 t/2)| rk4_hold "
         << rk4_error << ", CVODE Adams " << cvode_error);
    CHECK(rk4_error < 1e-12);
    CHECK(cvode_error < 1e-7);
  }
}

TEST_CASE(
    "Mode 1 integrates the attitude too: it starts at initial_state's q and turns at Omega0 + omega (Eq. 34), here "
    "omega = 0") {
  // Mode 1's law does not read q (it is output-only, after the gust states), but the loop carries
  // it: with ω(0) = 0 and d = 0, ω stays exactly 0 (see the test above), so Ω = Ω0 and q(t) has
  // the closed form of a constant rate, while σ decays.
  const Design d = f16_design();
  const auto loop = make_loop<Mode1>(d, sim::NoGust<double>());
  using Loop = std::decay_t<decltype(loop)>;
  const Quaternion<double> q0 = quaternion_from_euler(Euler321<double>{-0.7, 0.25, 2.0});
  const auto x0 = initial(loop, V3(100, -50, 30), V3::Zero(), q0);
  CHECK(x0.segment<4>(Loop::attitude_index) == q0);
  CHECK(Loop::attitude(x0) == q0);
  const auto exact = [&](double t) { return constant_rate_attitude(q0, d.trim.body_rate, t); };
  const auto by_cvode = cvode(loop, x0, cvode_options(sim::Method::adams, 5, 0.01, 0, 1e-10, 1e-14));
  const auto by_bdf = cvode(loop, x0, cvode_options(sim::Method::bdf, 5, 0.01, 0, 1e-10, 1e-14));
  const auto by_rk4 = rk4(loop, x0, rk4_options(40, 5, 0.01, 0));
  REQUIRE(by_cvode.report.ok());
  REQUIRE(by_bdf.report.ok());
  REQUIRE(by_rk4.report.ok());
  CHECK(Loop::attitude(by_cvode.x.front()) == q0);
  CHECK(Loop::attitude(by_rk4.x.front()) == q0);
  const double e_adams = attitude_error(by_cvode, exact), e_bdf = attitude_error(by_bdf, exact),
               e_rk4 = attitude_error(by_rk4, exact);
  WARN("mode 1, F-16, 5 s: max |q - q0 exp(Omega0 t/2)|: CVODE Adams " << e_adams << ", BDF " << e_bdf << ", rk4_hold "
                                                                       << e_rk4);
  CHECK(e_adams < 1e-7);
  CHECK(e_bdf < 1e-7);
  CHECK(e_rk4 < 1e-12);
}
