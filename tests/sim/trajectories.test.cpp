// Closed-loop trajectories against what the paper proves about them: exact decay laws (Secs. IV,
// VI.B), the torque-free attitude of Fig. 7, monotone Lyapunov functions (Lemma 1, Fig. 6) and the
// dissipation inequality behind the L2-gain bound (Theorem 1, Lemma 1; Figs. 4-5).
#include <catch2/catch.hpp>

#include <cmath>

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
  const auto loop = make_loop(d, hover_velocity_law, sim::NoGust<double>());
  const auto x0 = loop.initial_state(V3(100, 100, 100), V3(0.1, 0.1, 0.1), identity_quaternion<double>());  // Fig. 7
  // rtol 1e-10 per step; atol far below the smallest |σ| compared (1e-3 ft/s).
  const auto tr = simulate(loop, x0, cvode_options(sim::Method::adams, 0.1, 0.001, 0, 1e-10, 1e-16));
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
  const auto loop = make_loop(d, hover_velocity_law, sim::NoGust<double>());
  const auto x0 = loop.initial_state(V3(100, 100, 100), V3(0.1, 0.1, 0.1), identity_quaternion<double>());
  const auto tr = simulate(loop, x0, cvode_options(sim::Method::adams, 20.0, 0.01, 0, 1e-10, 1e-14));
  REQUIRE(tr.report.ok());
  const Matrix3<double>& im = d.body.inertia();
  const V3 w0 = x0.segment<3>(3);
  const double energy0 = 0.5 * w0.dot(im * w0), momentum0 = (im * w0).norm();
  double energy_error = 0, momentum_error = 0, drift = 0, angle = 0;
  for (const auto& x : tr.x) {
    const V3 w = x.segment<3>(3);
    energy_error = std::max(energy_error, std::abs(0.5 * w.dot(im * w) / energy0 - 1));
    momentum_error = std::max(momentum_error, std::abs((im * w).norm() / momentum0 - 1));
    drift = std::max(drift, std::abs(x.segment<4>(6).norm() - 1));
    angle = std::max(angle, geodesic_distance(Quaternion<double>(x.segment<4>(6))));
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
    const auto loop = make_loop(d, mode1_law, sim::NoGust<double>());
    const auto x0 = loop.initial_state(V3(100, -50, 30), V3::Zero(), identity_quaternion<double>());
    const double rate = decay_rate(d);
    const double duration = 10 / rate;  // ten time constants
    const auto tr = simulate(loop, x0, cvode_options(sim::Method::adams, duration, duration / 200, 0, 1e-10, 1e-16));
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
    xs.push_back(loop.initial_state(sigma, omega, rng.quaternion<double>()));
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
    const auto tr = simulate(loop, x0, cvode_options(sim::Method::bdf, duration, duration / 400, 0, 1e-9, 1e-12));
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
    check_lyapunov_decreases(make_loop(f16_design(), mode1_law, sim::NoGust<double>()), "mode 1", 1.0);
  }
  SECTION("mode 2, F-16, Eq. (39) corrected (ERRATA 1)") {
    check_lyapunov_decreases(make_loop(f16_design(Gains::bounds, true), mode2_law, sim::NoGust<double>()), "mode 2",
                             2.0);
  }
  SECTION("hover, Lynx, Eqs. (47) + (51)") {
    check_lyapunov_decreases(make_loop(lynx_design(), hover_law, sim::NoGust<double>()), "hover", 2.0);
  }
  SECTION("hover velocity loop alone, Lynx, Eq. (51)") {
    check_lyapunov_decreases(make_loop(lynx_design(), hover_velocity_law, sim::NoGust<double>()), "hover velocity",
                             0.5);
  }
}

namespace {

struct Dissipation {
  double worst_margin;  ///< max over t of [Ē + ½∫z̄ᵀz̄ − ½γ²∫d̄ᵀd̄] / (½γ²∫d̄ᵀd̄) (< 0: the inequality holds)
  double l2_gain;  ///< sqrt(∫z̄ᵀz̄ / ∫d̄ᵀd̄) at the end
};

template <class Loop>
Dissipation dissipation(const Loop& loop, const sim::SimulationOptions& o, std::uint64_t seed) {
  const auto x0 = loop.initial_state(V3::Zero(), V3::Zero(), identity_quaternion<double>());  // x(0) = 0
  const auto tr = simulate(loop, x0, o, seed);
  REQUIRE(tr.report.ok());
  const double gamma = loop.law().weights().gamma;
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
      const auto loop = make_loop(d, mode1_law, f16_dryden(d, length));
      const auto r = dissipation(loop, rk4_options(18, 10.0, 0.01, 0.01), seed);
      WARN("mode 1, bounds gains, L_w = " << length << " ft, seed " << seed << ": empirical L2 gain " << r.l2_gain
                                          << " (gamma = 2), worst relative dissipation margin " << r.worst_margin);
      CHECK(r.worst_margin < 0);
      CHECK(r.l2_gain < d.weights.gamma);
    }
  }
  SECTION("mode 2 (certificate of Eq. 42, an upper bound of the HJPDI)") {
    const Design d2 = f16_design(Gains::bounds, true);
    const auto loop = make_loop(d2, mode2_law, f16_dryden(d2, 1750.0));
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
    const auto loop = make_loop(d, mode1_law, f16_dryden(d, length));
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
  const auto gusty = make_loop(d, mode2_law, f16_dryden(d, 1750.0));
  const auto x0 =
      gusty.initial_state(V3(50, -20, 10), V3(0.2, -0.1, 0.1), quaternion_from_euler(Euler321<double>{0.5, 0.2, -0.3}));
  double drift_holds = 0;
  for (const auto& x : simulate(gusty, x0, rk4_options(40, 2.0, 0.01, 0.01)).x)
    drift_holds = std::max(drift_holds, std::abs(x.segment<4>(6).norm() - 1));
  const auto calm = make_loop(d, mode2_law, sim::NoGust<double>());
  const auto y0 =
      calm.initial_state(V3(50, -20, 10), V3(0.2, -0.1, 0.1), quaternion_from_euler(Euler321<double>{0.5, 0.2, -0.3}));
  double drift_free = 0;
  for (const auto& x : simulate(calm, y0, cvode_options(sim::Method::bdf, 2.0, 0.01, 0, 1e-8, 1e-10)).x)
    drift_free = std::max(drift_free, std::abs(x.segment<4>(6).norm() - 1));
  WARN("max | |q| - 1 |: rk4_hold with re-normalization every 0.01 s hold "
       << drift_holds << ", CVODE BDF rtol 1e-8 without holds " << drift_free);
  CHECK(drift_holds < 1e-7);  // one hold's drift at most (the outputs precede the re-normalization)
  CHECK(drift_free < 1e-7);   // a few rtol over the whole run
}
