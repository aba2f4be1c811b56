// design/within_limits.hpp: min_gamma and max_performance against dense searches that share only
// the loop margins and the mode classes' own certificate() with them (the objective is recomputed
// here by its own bisection), the decoupling of the force and moment channels the search relies
// on, and the limits of the result on the full frequency grid.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <nlhinf/design/within_limits.hpp>

#include "design_fixtures.hpp"

using namespace nlhinf;
using design_test::trim_of;

namespace {

struct Case {
  LimitedProblem problem;
  Normalizationd n;
};

Case make_case(ModeId mode, const MassPropertiesd& body, const Trim<double>& trim, double speed,
               const ImplementationLimits& limits) {
  const auto n = Normalizationd::create(body, trim, speed).value();
  const DesignWeightsd w{2.0, 1.0, 1.0, 1.0, 1.0};
  return Case{LimitedProblem{DesignProblem{mode, n.normalize(body), n.normalize(trim), w},
                             ControlGains<double>{n.gain_sigma(), n.gain_omega(), n.gain_omega_eps()},
                             LoopModel{mode, body, trim, w, Plantd::of(body)}, limits},
              n};
}

using design_test::lambda;

/// The test's own objectives: plain bisections on the certificate (γ on a log scale, s likewise).
double reference_least_gamma(const DesignProblem& p, const ControlGains<double>& g) {
  DesignWeightsd w = p.weights;
  const auto ok = [&](double gamma) {
    w.gamma = gamma;
    return lambda(p, w, g) < 0;
  };
  double lo = p.weights.rho_u * (1 + 1e-12), hi = 1e6 * p.weights.rho_u;
  if (!ok(hi)) return std::numeric_limits<double>::infinity();
  for (int i = 0; i < 200; ++i) {
    const double mid = std::sqrt(lo * hi);
    (ok(mid) ? hi : lo) = mid;
  }
  return hi;
}

double reference_largest_scale(const DesignProblem& p, const ControlGains<double>& g) {
  const auto ok = [&](double s) {
    DesignWeightsd w = p.weights;
    w.rho_sigma *= s;
    w.rho_omega *= s;
    w.rho_eta *= s;
    return lambda(p, w, g) < 0;
  };
  double lo = 1e-30, hi = 1e30;
  if (!ok(lo)) return 0;
  for (int i = 0; i < 200; ++i) {
    const double mid = std::sqrt(lo * hi);
    (ok(mid) ? lo : hi) = mid;
  }
  return lo;
}

bool admissible(const Case& c, const ControlGains<double>& g, ChannelGroup group) {
  const ControlGains<double> phys = physical_gains(g, c.problem.to_physical);
  analysis::MarginOptions<double> coarse;
  coarse.points_per_decade = 30;
  const LoopTiming t = loop_timing(linear_loop(c.problem.model, phys), c.problem.limits.sample_rate_hz, group, coarse);
  return judge(t, c.problem.limits).met();
}

std::vector<double> log_grid(double center, double decades, int per_decade) {
  std::vector<double> out;
  for (int i = -static_cast<int>(decades * per_decade); i <= static_cast<int>(decades * per_decade); ++i)
    out.push_back(center * std::pow(10.0, static_cast<double>(i) / per_decade));
  return out;
}

/// The largest scale (reference_largest_scale) over the admissible points of a dense grid of
/// (Cω, Cωε) around `gains` — 10 per decade over ±1 decade — at its Cσ (the velocity loop's own
/// frontier); 0 when no point is admissible.
double best_scale_on_moment_grid(const Case& c, const ControlGains<double>& gains) {
  double best = 0;
  for (double w : log_grid(gains.c_omega, 1.0, 10))
    for (double e : log_grid(gains.c_omega_eps, 1.0, 10)) {
      const ControlGains<double> g{gains.c_sigma, w, e};
      if (!admissible(c, g, ChannelGroup::moments)) continue;
      best = std::max(best, reference_largest_scale(c.problem.problem, g));
    }
  return best;
}

}  // namespace

TEST_CASE("within limits: the force channels' margins do not depend on the moment gains, nor the moments' on C_sigma") {
  ImplementationLimits none;
  const Case c =
      make_case(design_test::velocity_attitude(), design_test::f16_body(), trim_of(500, 20, 2, 0, 0, 0), 500, none);
  const auto timing = [&](const ControlGains<double>& g, ChannelGroup group) {
    const ControlGains<double> phys = physical_gains(g, c.problem.to_physical);
    return loop_timing(linear_loop(c.problem.model, phys), 0, group);
  };
  const LoopTiming f1 = timing({2.0, 3.0, 1.0}, ChannelGroup::forces),
                   f2 = timing({2.0, 0.3, 5.0}, ChannelGroup::forces);
  CHECK(f1.delay_margin_s == Approx(f2.delay_margin_s).epsilon(1e-9));
  CHECK(f1.crossover_rad_s == Approx(f2.crossover_rad_s).epsilon(1e-9));
  const LoopTiming m1 = timing({2.0, 3.0, 1.0}, ChannelGroup::moments),
                   m2 = timing({0.02, 3.0, 1.0}, ChannelGroup::moments);
  CHECK(m1.delay_margin_s == Approx(m2.delay_margin_s).epsilon(1e-9));
  CHECK(m1.crossover_rad_s == Approx(m2.crossover_rad_s).epsilon(1e-9));
}

TEST_CASE(
    "min_gamma and max_performance, F-16 mode 1 at the paper's trim with 2 ms of delay margin: the corner of a dense "
    "search") {
  ImplementationLimits limits;
  limits.min_delay_margin_s = 0.002;
  const Case c = make_case(design_test::velocity_body_rate(), design_test::f16_body(),
                           trim_of(500, 20, 2, 0.1, 0.1, 0.1), 500, limits);
  const LimitedDesignResult g = design_min_gamma(c.problem);
  const LimitedDesignResult s = design_max_performance(c.problem);
  REQUIRE(g.status == DesignStatus::ok);
  REQUIRE(s.status == DesignStatus::ok);
  CHECK(g.limits_met);
  CHECK(s.limits_met);
  CHECK(g.timing.delay_margin_s >= 0.002);
  CHECK(g.lambda_max < 0);
  CHECK(s.lambda_max < 0);
  // Dense 1-D scans of each group (the test's own, 100 per decade), then the objective on the
  // product of the admissible values: nothing beats the designs.
  std::vector<double> sigmas, omegas;
  for (double x : log_grid(g.gains.c_sigma, 1.0, 100))
    if (admissible(c, {x, g.gains.c_omega, 0}, ChannelGroup::forces)) sigmas.push_back(x);
  for (double x : log_grid(g.gains.c_omega, 1.0, 100))
    if (admissible(c, {g.gains.c_sigma, x, 0}, ChannelGroup::moments)) omegas.push_back(x);
  REQUIRE(!sigmas.empty());
  REQUIRE(!omegas.empty());
  double best_gamma = std::numeric_limits<double>::infinity(), best_scale = 0;
  for (std::size_t i = 0; i < sigmas.size(); i += 5)
    for (std::size_t j = 0; j < omegas.size(); j += 5) {
      best_gamma = std::min(best_gamma, reference_least_gamma(c.problem.problem, {sigmas[i], omegas[j], 0}));
      best_scale = std::max(best_scale, reference_largest_scale(c.problem.problem, {sigmas[i], omegas[j], 0}));
    }
  best_gamma = std::min(best_gamma, reference_least_gamma(c.problem.problem, {sigmas.back(), omegas.back(), 0}));
  best_scale = std::max(best_scale, reference_largest_scale(c.problem.problem, {sigmas.back(), omegas.back(), 0}));
  INFO("gamma " << g.weights.gamma << " vs grid " << best_gamma << "; scale " << s.weight_scale << " vs "
                << best_scale);
  CHECK(g.weights.gamma <= best_gamma * (1 + 1e-5));
  CHECK(s.weight_scale >= best_scale * (1 - 1e-5));
  // And the design is the grid's corner to the grid's resolution (1 % in each gain).
  CHECK(g.weights.gamma >= best_gamma * (1 - 0.02));
  CHECK(s.weight_scale <= best_scale * (1 + 0.05));
}

TEST_CASE(
    "max_performance, Lynx hover at 100 Hz with 60 ms of delay margin: certified, limits met, and no point of a dense "
    "moment-gain grid does better") {
  ImplementationLimits limits;
  limits.min_delay_margin_s = 0.06;
  limits.sample_rate_hz = 100;
  const Case c = make_case(design_test::hover(), design_test::lynx_body(), trim_of(0, 0, 0, 0, 0, 0), 100, limits);
  const LimitedDesignResult s = design_max_performance(c.problem);
  REQUIRE(s.status == DesignStatus::ok);
  CHECK(s.limits_met);
  CHECK(s.timing.delay_margin_s >= 0.065);
  CHECK(s.timing.hold_spectral_radius < 1);
  CHECK(s.lambda_max < 0);
  CHECK(s.weight_scale > 0);
  // The paper's weights (s = 1) are far out of reach: min_gamma at them is infeasible.
  CHECK(design_min_gamma(c.problem).status == DesignStatus::infeasible);
  const double best = best_scale_on_moment_grid(c, s.gains);
  INFO("scale " << s.weight_scale << " vs grid " << best);
  CHECK(s.weight_scale >= best * (1 - 1e-5));
  CHECK(s.weight_scale <= best * 1.5);  // the grid's spacing is 26 % in each gain
}

TEST_CASE("within limits: a limit beyond the certificate's price is infeasible, F-16 mode 1 at 60 ms") {
  ImplementationLimits limits;
  limits.min_delay_margin_s = 0.06;
  const Case c = make_case(design_test::velocity_body_rate(), design_test::f16_body(),
                           trim_of(500, 20, 2, 0.1, 0.1, 0.1), 500, limits);
  const LimitedDesignResult g = design_min_gamma(c.problem);
  const LimitedDesignResult s = design_max_performance(c.problem);
  CHECK(g.status == DesignStatus::infeasible);
  CHECK(s.status == DesignStatus::infeasible);
  CHECK(g.limits_met);  // the best point found meets the limits; no γ or s certifies it
  CHECK_FALSE(g.lambda_max < 0);
}

TEST_CASE("within limits: invalid problems are refused with the core's reason") {
  ImplementationLimits limits;
  limits.min_delay_margin_s = 0.01;
  Case c = make_case(design_test::velocity_body_rate(), design_test::f16_body(), trim_of(500, 20, 2, 0.1, 0.1, 0.1),
                     500, limits);
  c.problem.problem.weights.rho_u = -1;
  const LimitedDesignResult r = design_max_performance(c.problem);
  CHECK(r.status == DesignStatus::invalid_problem);
  CHECK(r.problem_status != Status::ok);
}

TEST_CASE(
    "max_performance, F-16 velocity_attitude at the paper's trim with 2 ms of delay margin: certified, limits met, and "
    "no point of a dense moment-gain grid does better") {
  ImplementationLimits limits;
  limits.min_delay_margin_s = 0.002;
  const Case c =
      make_case(design_test::velocity_attitude(), design_test::f16_body(), trim_of(500, 20, 2, 0, 0, 0), 500, limits);
  const LimitedDesignResult s = design_max_performance(c.problem);
  REQUIRE(s.status == DesignStatus::ok);
  CHECK(s.limits_met);
  CHECK(s.timing.delay_margin_s >= 0.002);
  CHECK(s.lambda_max < 0);
  const double best = best_scale_on_moment_grid(c, s.gains);
  INFO("scale " << s.weight_scale << " vs grid " << best);
  CHECK(best > 0);
  CHECK(s.weight_scale >= best * (1 - 1e-5));
  CHECK(s.weight_scale <= best * 1.5);
}

TEST_CASE(
    "within limits: the bracketed search closes smooth, kinked and on-the-root brackets to the tolerance, in few "
    "probes") {
  using detail::Probe;
  struct Function {
    const char* name;
    double root;
    double (*value)(double);  // ≥ 0 on the good side x < root
  };
  const Function functions[] = {{"smooth", 0.7, [](double x) { return std::exp(-x) - std::exp(-0.7); }},
                                // Two slopes 1e6 apart, as λmax where two eigenvalues cross.
                                {"kinked", 0.3, [](double x) { return x < 0.3 ? 1e-6 * (0.3 - x) : 0.3 - x; }},
                                // Zero on the root itself, and on the bad side (not good): λmax = 0 is not certified.
                                {"flat after the root", 0.45, [](double x) { return x < 0.45 ? 0.45 - x : 0.0; }}};
  for (const Function& f : functions) {
    for (bool logarithmic : {false, true}) {
      INFO(f.name << (logarithmic ? " (log)" : ""));
      int probes = 0;
      const auto at = [&](double x) {
        ++probes;
        const double v = f.value(x);
        return Probe::of(x < f.root, v);
      };
      double good = 0.01, bad = 1.0;
      detail::shrink_bracket(good, at(good), bad, at(bad), logarithmic, 1e-10, 300, at);
      CHECK(good < f.root);
      CHECK(bad >= f.root);
      CHECK(bad - good <= 1e-10 * bad);
      // Bisection needs 34 probes from this bracket (38 in log x); the bound is that plus the 8
      // probes the estimate may waste and one per extra run. Smooth: superlinear.
      CHECK(probes <= 48);
      if (std::string(f.name) == "smooth") CHECK(probes <= 14);
    }
  }
}
