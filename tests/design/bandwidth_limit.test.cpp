// design/bandwidth_limit.hpp and design/implementation_limits.hpp: the least certified rate gain
// against dense searches of the mode classes' own certificate(), the limit's delay margin and
// sample rate against closed forms of a decoupled vehicle and against a dense search of certified
// designs, and the zero-order-hold check against the characteristic polynomial of the sampled
// recursion.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <vector>

#include <nlhinf/design/bandwidth_limit.hpp>

#include "design_fixtures.hpp"

using namespace nlhinf;
using design_test::trim_of;

namespace {

constexpr double kPi = 3.141592653589793;

using design_test::lambda;

DesignWeightsd with_performance(const DesignWeightsd& w, double rho_sigma, double rho_omega, double rho_eta) {
  DesignWeightsd out = w;
  out.rho_sigma = rho_sigma;
  out.rho_omega = rho_omega;
  out.rho_eta = rho_eta;
  return out;
}

/// Whether any point of a dense grid of other gains and weights certifies rate gain `c_omega`.
bool any_certified(const DesignProblem& p, double c_omega) {
  const double scale = c_omega;
  for (double rs : {1e-12, 1e-6, 1e-3, 1.0})
    for (double rw : {1e-12, 1e-6, 1e-3, 1.0})
      for (int i = -40; i <= 40; ++i) {
        const double cs = scale * std::pow(10.0, i / 10.0);
        for (double ce : {1e-9, 1e-6, 1e-3, 1e-1}) {
          const ControlGains<double> g{cs, c_omega, gains_used_by(p.mode).c_omega_eps ? ce * scale : 0.0};
          if (lambda(p, with_performance(p.weights, rs, rw, 1e-12), g) < 0) return true;
          if (!gains_used_by(p.mode).c_omega_eps) break;
        }
      }
  return false;
}

LoopModel physical_model(ModeId mode, const MassPropertiesd& body, const Trim<double>& trim, const DesignWeightsd& w) {
  return LoopModel{mode, body, trim, w, Plantd::of(body)};
}

ControlGains<double> to_physical_factors(const Normalizationd& n) {
  return {n.gain_sigma(), n.gain_omega(), n.gain_omega_eps()};
}

}  // namespace

TEST_CASE("certified rate gain: just above the infimum a design is certified, just below none of a dense grid is") {
  // Mode 1 with Ω0 ≠ 0 (the bisection on Q) and mode 2, F-16 and Lynx, normalized and physical.
  const std::vector<DesignProblem> problems{
      design_test::f16_mode1(), design_test::f16_mode2(), design_test::lynx_mode1(),
      DesignProblem{design_test::velocity_body_rate(), design_test::f16_body(), trim_of(500, 20, 2, 0.1, 0.1, 0.1),
                    DesignWeightsd{}},
      DesignProblem{design_test::velocity_body_rate(), design_test::f16_body(), trim_of(300, 0, 10, 0.3, -0.2, 0.1),
                    DesignWeightsd{3.0, 1.0, 1.0, 1.0, 0.5}}};
  for (const DesignProblem& p : problems) {
    const double c = certified_rate_gain_infimum(p);
    INFO(p.mode.name() << " C* = " << c);
    REQUIRE(c > 0);
    // Above: tiny performance weights and a velocity gain of the rate gain's size certify it.
    const ControlGains<double> above{c, c * (1 + 1e-6), gains_used_by(p.mode).c_omega_eps ? 1e-9 * c : 0.0};
    CHECK(lambda(p, with_performance(p.weights, 1e-12, 1e-12, 1e-20), above) < 0);
    // Below: nothing in four decades of weights, eight of velocity gain, four of attitude gain.
    CHECK_FALSE(any_certified(p, c * (1 - 1e-6)));
  }
}

TEST_CASE(
    "certified rate gain with Omega0 = 0 is m_s |Sigma0| gamma^2 rho_u^2 / (gamma^2 - rho_u^2) in modes 1 and 2") {
  const DesignWeightsd w{2.5, 1.0, 1.0, 1.0, 0.8};
  const Trim<double> trim = trim_of(400, -30, 25, 0, 0, 0);
  const double expected = design_test::f16_body().mass() * trim.velocity.norm() * w.gamma * w.gamma * w.rho_u *
                          w.rho_u / (w.gamma * w.gamma - w.rho_u * w.rho_u);
  for (ModeId mode : {design_test::velocity_body_rate(), design_test::velocity_attitude()}) {
    const double c = certified_rate_gain_infimum(DesignProblem{mode, design_test::f16_body(), trim, w});
    CHECK(std::abs(c - expected) <= 1e-12 * expected);
  }
}

TEST_CASE("certified rate gain: no floor in hover, none for the velocity-only hover, NaN when gamma <= rho_u") {
  const DesignProblem hover =
      design_test::problem(design_test::hover(), design_test::lynx_body(), trim_of(0, 0, 0, 0, 0, 0), 10);
  CHECK(certified_rate_gain_infimum(hover) == 0);
  DesignProblem only = hover;
  only.mode = design_test::hover_velocity_only();
  CHECK(std::isnan(certified_rate_gain_infimum(only)));
  DesignProblem bad = design_test::f16_mode1();
  bad.weights.gamma = bad.weights.rho_u;
  CHECK(std::isnan(certified_rate_gain_infimum(bad)));
  // Without a floor nothing limits the margins.
  const auto n = Normalizationd::create(design_test::lynx_body(), 10.0).value();
  const CertifiedBandwidthLimit limit =
      certified_bandwidth_limit(hover, to_physical_factors(n),
                                physical_model(hover.mode, design_test::lynx_body(), trim_of(0, 0, 0, 0, 0, 0), {}));
  CHECK(limit.max_delay_margin_s == std::numeric_limits<double>::infinity());
  CHECK(limit.min_sample_rate_hz == 0);
}

TEST_CASE(
    "bandwidth limit of a decoupled vehicle: the rate loop's pole p* = C*/(rho_u^2 Ixx), delay margin pi/(2p*), hold "
    "rate p*/2") {
  // Diagonal inertia and Ω0 = 0: the roll loop broken alone is L = p/s (the other loops close on
  // other axes), so its delay margin is exactly π/(2p); sampled, ω_{k+1} = (1 − pT) ω_k is stable
  // for pT < 2, stricter than the half-sample rule T/2 < π/(2p).
  const MassPropertiesd body =
      MassPropertiesd::create(636.6, InertiaComponents<double>{9496.0, 55814.0, 63100.0, 0.0, 0.0, 0.0}).value();
  const Trim<double> trim = trim_of(500, 0, 0, 0, 0, 0);
  const DesignWeightsd w{2.0, 1.0, 1.0, 1.0, 1.0};
  for (ModeId mode : {design_test::velocity_body_rate(), design_test::velocity_attitude()}) {
    const auto n = Normalizationd::create(body, trim, 500.0).value();
    const DesignProblem p{mode, n.normalize(body), n.normalize(trim), w};
    const CertifiedBandwidthLimit limit =
        certified_bandwidth_limit(p, to_physical_factors(n), physical_model(mode, body, trim, w));
    const double pole = limit.rate_gain * n.gain_omega() / (w.rho_u * w.rho_u * 9496.0);
    INFO(mode.name() << " pole " << pole);
    // m_s r_g |Σ0| γ²/(γ² − ρu²) / Ixx: 445 rad/s for the F-16 at 500 ft/s.
    CHECK(std::abs(pole - 636.6 * std::sqrt(63100.0 / 636.6) * 500.0 * 4.0 / 3.0 / 9496.0) < 1e-9 * pole);
    CHECK(limit.delay_channel == 3);
    CHECK(std::abs(limit.max_delay_margin_s - kPi / (2 * pole)) < 1e-6 * limit.max_delay_margin_s);
    CHECK(std::abs(limit.min_crossover_rad_s - pole) < 1e-6 * pole);
    CHECK(std::abs(limit.min_sample_rate_hz - pole / 2) < 1e-6 * pole);
  }
}

TEST_CASE("max certified delay margin is the supremum of a dense search over certified designs (F-16 modes 1 and 2)") {
  for (const DesignProblem& p : {design_test::f16_mode1(), design_test::f16_mode2()}) {
    const MassPropertiesd body = design_test::f16_body();
    const Trim<double> trim =
        p.mode == design_test::velocity_body_rate() ? trim_of(500, 20, 2, 0.1, 0.1, 0.1) : trim_of(500, 20, 2, 0, 0, 0);
    const auto n = Normalizationd::create(body, trim, 500.0).value();
    const LoopModel model = physical_model(p.mode, body, trim, p.weights);
    const CertifiedBandwidthLimit limit = certified_bandwidth_limit(p, to_physical_factors(n), model);
    INFO(p.mode.name() << " limit " << limit.max_delay_margin_s);
    REQUIRE(limit.max_delay_margin_s > 0);
    double best = 0, previous = std::numeric_limits<double>::infinity();
    const bool attitude = gains_used_by(p.mode).c_omega_eps;
    for (double rate : {1e-6, 1e-3, 1e-2, 0.1, 0.3, 1.0, 3.0, 10.0}) {
      double best_here = 0;
      for (double other : {1e-6, 1e-3, 1e-1, 1.0}) {
        const ControlGains<double> g{other * limit.rate_gain, limit.rate_gain * (1 + rate),
                                     attitude ? other * 1e-3 * rate * limit.rate_gain : 0.0};
        // Certified with some weights (tiny ones; Cω > C* is all it takes, Cωε small beside the excess).
        INFO("rate " << rate << " other " << other);
        REQUIRE(lambda(p, with_performance(p.weights, 1e-20, 1e-20, 1e-40), g) < 0);
        const double margin = loop_timing(linear_loop(model, physical_gains(g, to_physical_factors(n)))).delay_margin_s;
        CHECK(margin <= limit.max_delay_margin_s * (1 + 1e-9));
        best_here = std::max(best_here, margin);
      }
      CHECK(best_here <= previous * (1 + 1e-9));  // the margin falls as the rate gain grows
      previous = best_here;
      best = std::max(best, best_here);
    }
    CHECK(best >= limit.max_delay_margin_s * (1 - 1e-4));  // and the search reaches it
  }
}

TEST_CASE("zero-order hold: the sampled loop's spectral radius is the largest root of its characteristic polynomial") {
  // ẋ = v, u = −p x, command of kT applied over [kT + τ, (k+1)T + τ), τ = dT + δ:
  // x_{k+1} = x_k − p(T − δ) x_{k−d} − pδ x_{k−d−1}, so z^{d+2} − z^{d+1} + p(T − δ) z + pδ = 0.
  const double p = 40.0, period = 0.01;
  for (double tau : {0.0, 0.004, 0.01, 0.013, 0.0275}) {
    analysis::LinearLoop<double> loop;
    loop.a.setZero(1, 1);
    loop.b.setZero(1, 6);
    loop.k.setZero(6, 1);
    loop.b(0, 0) = 1;
    loop.k(0, 0) = -p;
    loop.delay = tau;
    const int d = static_cast<int>(std::floor(tau / period));
    const double delta = tau - d * period;
    // Companion matrix of z^{d+2} + c_{d+1} z^{d+1} + … + c_0.
    const int deg = d + 2;
    Eigen::VectorXd c = Eigen::VectorXd::Zero(deg);  // c_0 … c_{deg−1}
    c(deg - 1) = -1;
    c(1) += p * (period - delta);
    c(0) += p * delta;
    Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(deg, deg);
    for (int i = 1; i < deg; ++i) companion(i, i - 1) = 1;
    for (int i = 0; i < deg; ++i) companion(i, deg - 1) = -c(i);
    const double expected = Eigen::EigenSolver<Eigen::MatrixXd>(companion).eigenvalues().cwiseAbs().maxCoeff();
    INFO("tau = " << tau);
    CHECK(std::abs(zero_order_hold_spectral_radius(loop, period) - expected) < 1e-12);
  }
  analysis::LinearLoop<double> invalid;
  CHECK(std::isnan(zero_order_hold_spectral_radius(invalid, 0.01)));
}

TEST_CASE(
    "implementation limits: the hold's half-sample lag counts against the delay margin, each limit judged alone") {
  LoopTiming t;
  t.delay_margin_s = 0.05;
  t.crossover_rad_s = 20;
  t.stable = true;
  t.hold_spectral_radius = 0.9;
  ImplementationLimits l;
  CHECK_FALSE(l.any());
  CHECK(judge(t, l).met());
  l.min_delay_margin_s = 0.04;
  l.sample_rate_hz = 100;  // needs 0.04 + 0.005
  CHECK(l.required_delay_margin_s() == Approx(0.045).epsilon(1e-15));
  CHECK(judge(t, l).met());
  l.sample_rate_hz = 50;  // needs 0.05: met at equality
  CHECK(judge(t, l).delay);
  l.sample_rate_hz = 40;
  CHECK_FALSE(judge(t, l).delay);
  CHECK(judge(t, l).hold);
  t.hold_spectral_radius = 1.0;
  CHECK_FALSE(judge(t, l).hold);
  l.max_crossover_rad_s = 19.9;
  CHECK_FALSE(judge(t, l).crossover);
  t.stable = false;
  CHECK_FALSE(judge(t, l).stable);
}
