// `design` and `linearize` against independent evidence: the core's own functions, the ERRATA
// table of analytic bounds, and hand-derived numbers.
#include <catch2/catch.hpp>

#include <charconv>
#include <cmath>
#include <string>

#include <nlhinf/control/hover.hpp>
#include <nlhinf/control/velocity_attitude.hpp>
#include <nlhinf/control/velocity_body_rate.hpp>
#include <nlhinf/core/rigid_body.hpp>

#include "cli/commands/design.hpp"
#include "cli/commands/linearize.hpp"
#include "cli/errors.hpp"
#include "cli/scenario.hpp"

using namespace nlhinf::cli;

namespace {

const std::string kScenarios = std::string(NLHINF_SOURCE_DIR) + "/data/scenarios/";

DesignRow design_of(const std::string& name, const std::vector<Override>& overrides = {}) {
  return compute_design(load_scenario(kScenarios + name, overrides));
}

double parse(const std::string& text) {
  double x = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), x);
  REQUIRE(r.ec == std::errc());
  return x;
}

}  // namespace

TEST_CASE("design: the paper's printed F-16 gains give lambda_max_bar = +0.2674, not -11.78 (ERRATA, Sec. VII.D)") {
  const DesignRow r = design_of("f16_velocity_body_rate.toml");
  CHECK(r.lambda_max_bar == Approx(0.2674).margin(5e-5));
  CHECK(r.lambda_max == Approx(1.07e7).epsilon(5e-3));
  CHECK(*r.bound_c_sigma_bar == Approx(0.8165).margin(5e-5));  // Eq. (30a)
  CHECK(std::isinf(*r.bound_c_omega_bar));                     // C_sigma_bar is below its bound: no C_omega works
  CHECK(r.J == Approx(0.0454).margin(5e-5));                   // J does reproduce the paper
  CHECK_FALSE(r.feasible);
  CHECK_FALSE(r.c_omega_eps_bar);
  CHECK_FALSE(r.c_eta);
  CHECK_FALSE(design_warning(r).empty());
}

TEST_CASE("design: physical and barred gains are related by Eq. (58)") {
  const Scenario s = load_scenario(kScenarios + "f16_velocity_body_rate.toml");
  const DesignRow r = compute_design(s);
  const double m = 636.6, u0 = 500.0, rg = std::sqrt(s.vehicle.body.inertia_norm() / m);
  CHECK(*r.c_sigma == Approx(m * u0 / rg * 0.0356).epsilon(1e-14));
  CHECK(*r.c_omega == Approx(m * u0 * rg * 0.0281).epsilon(1e-14));
  // And back: the same gains given in physical units give the same row.
  const DesignRow p = design_of("f16_velocity_body_rate.toml", {{"controller.gains", "\"physical\""},
                                                                {"controller.c_sigma", std::to_string(*r.c_sigma)},
                                                                {"controller.c_omega", std::to_string(*r.c_omega)}});
  CHECK(*p.c_sigma_bar == Approx(0.0356).epsilon(1e-6));
  CHECK(p.lambda_max == Approx(r.lambda_max).epsilon(1e-5));
}

TEST_CASE("design bounds: each gain is margin x its analytic bound, C_sigma first, then C_omega_eps, then C_omega") {
  SECTION("F-16 mode 1, Eq. (30): 1.1 x 0.8165 and 1.1 x 3.3101 (ERRATA table)") {
    const DesignRow r = design_of("f16_velocity_body_rate_bounds.toml");
    CHECK(*r.c_sigma_bar == 1.1 * *r.bound_c_sigma_bar);
    CHECK(*r.c_omega_bar == 1.1 * *r.bound_c_omega_bar);  // the bound at the design's C_sigma_bar
    CHECK(*r.bound_c_sigma_bar == Approx(0.8165).margin(5e-5));
    CHECK(*r.bound_c_omega_bar == Approx(3.3101).margin(5e-5));
    CHECK(r.feasible);
    CHECK(r.lambda_max_bar < 0);
  }
  SECTION("F-16 mode 1 in physical units: 1.1 x 20.601 slug/s and 1.1 x 1.0342e6 ft lb s (ERRATA table)") {
    const DesignRow r = design_of("f16_velocity_body_rate_bounds.toml", {{"controller.gains", "\"physical\""}});
    CHECK(*r.c_sigma == Approx(1.1 * 20.601).epsilon(5e-5));
    CHECK(*r.c_omega == Approx(1.1 * 1.0342e6).epsilon(5e-5));
    CHECK(r.feasible);
    CHECK(r.lambda_max < 0);
  }
  SECTION("F-16 velocity_attitude, Eq. (43)") {
    const Scenario s = load_scenario(kScenarios + "f16_velocity_attitude.toml");
    const DesignRow r = compute_design(s);
    const nlhinf::DesignWeightsd& w = s.controller.weights;
    const auto body = s.normalization.normalize(s.vehicle.body);
    const auto trim = s.normalization.normalize(s.trim.trim);
    CHECK(*r.bound_c_omega_eps_bar == Approx(3.6276).margin(5e-5));  // ERRATA table
    CHECK(*r.c_sigma_bar == 1.1 * nlhinf::VelocityAttitudeModed::c_sigma_bound(body, w));
    CHECK(*r.c_omega_eps_bar == 1.1 * nlhinf::VelocityAttitudeModed::c_omega_eps_bound(w));
    CHECK(*r.c_omega_bar ==
          1.1 * nlhinf::VelocityAttitudeModed::c_omega_bound(body, trim, w, *r.c_sigma_bar, *r.c_omega_eps_bar));
    // Hand evaluation of Eq. (43c) corrected (ERRATA 3) at those gains: kappa = 1/4 - 1.
    const double cs = *r.c_sigma_bar, ce = *r.c_omega_eps_bar, kappa = -0.75;
    const double v2 = 1.0 + 0.04 * 0.04 + 0.004 * 0.004;  // |Sigma0_bar|^2
    const double bracket = (3 * ce + 0.5) - 2 * v2 * cs * cs / (2 * kappa * cs * cs + 1);
    CHECK(*r.bound_c_omega_bar == Approx(std::sqrt(bracket * 4.0 / 3.0)).epsilon(1e-12));
    CHECK(*r.c_eta_bar == Approx(*r.c_omega_bar * ce * 0.75).epsilon(1e-14));  // Eq. (41)
    CHECK(r.feasible);
  }
  SECTION("Lynx hover, Eqs. (53), (49) corrected") {
    const DesignRow r = design_of("lynx_hover.toml");
    CHECK(*r.bound_c_sigma_bar == Approx(0.8165).margin(5e-5));  // ERRATA table
    CHECK(*r.c_sigma_bar == 1.1 * *r.bound_c_sigma_bar);
    CHECK(*r.c_omega_eps_bar == 1.1 * *r.bound_c_omega_eps_bar);
    CHECK(*r.c_omega_bar == 1.1 * *r.bound_c_omega_bar);
    // Eq. (49) corrected with ||I_M_bar|| = 1: sqrt(4/3 (3 C_omega_eps + 1/2)).
    CHECK(*r.bound_c_omega_bar == Approx(std::sqrt(4.0 / 3.0 * (3 * *r.c_omega_eps_bar + 0.5))).epsilon(1e-14));
    CHECK(r.feasible);
  }
  SECTION("Lynx hover velocity loop only, Eq. (53)") {
    const DesignRow r = design_of("lynx_hover_velocity_only.toml");
    CHECK(*r.c_sigma_bar == 1.1 * *r.bound_c_sigma_bar);
    CHECK(r.J == *r.c_sigma_bar);
    CHECK_FALSE(r.c_omega_bar);
    CHECK_FALSE(r.bound_c_omega_bar);
    // The loop's certificate is scalar: 1/2 kappa C^2 + 1/4 (m_bar = 1, rho = 1).
    CHECK(r.lambda_max_bar == Approx(0.5 * -0.75 * *r.c_sigma_bar * *r.c_sigma_bar + 0.25).epsilon(1e-12));
    CHECK(r.feasible);
  }
}

TEST_CASE(
    "design: the F-16 attitude-mode bound of Eq. (43c) at C_omega_eps = its bound matches the ERRATA table (5.0435, "
    "1.0196e6)") {
  const Scenario s = load_scenario(kScenarios + "f16_velocity_attitude.toml");
  const nlhinf::DesignWeightsd& w = s.controller.weights;
  const double ce = nlhinf::VelocityAttitudeModed::c_omega_eps_bound(w);
  const auto body = s.normalization.normalize(s.vehicle.body);
  const auto trim = s.normalization.normalize(s.trim.trim);
  const double cs = 1.1 * nlhinf::VelocityAttitudeModed::c_sigma_bound(body, w);
  CHECK(nlhinf::VelocityAttitudeModed::c_omega_bound(body, trim, w, cs, ce) == Approx(5.0435).margin(5e-5));
  const double cs_physical = 1.1 * nlhinf::VelocityAttitudeModed::c_sigma_bound(s.vehicle.body, w);
  CHECK(nlhinf::VelocityAttitudeModed::c_omega_bound(s.vehicle.body, s.trim.trim, w, cs_physical, ce) ==
        Approx(1.0196e6).epsilon(5e-5));
}

TEST_CASE("design: the Lynx hover bounds at C_omega_eps = its bound match the ERRATA table (3.8958, 394.54)") {
  const Scenario s = load_scenario(kScenarios + "lynx_hover.toml");
  const nlhinf::DesignWeightsd& w = s.controller.weights;
  const auto body = s.normalization.normalize(s.vehicle.body);
  const double ce = nlhinf::HoverAttitudeLoop<double>::c_omega_eps_bound(w);
  CHECK(nlhinf::HoverAttitudeLoop<double>::c_omega_bound(body, w, ce) == Approx(3.8958).margin(5e-5));
  CHECK(nlhinf::HoverAttitudeLoop<double>::c_omega_bound(s.vehicle.body, w, ce) == Approx(394.54).margin(5e-3));
}

TEST_CASE(
    "design: open_loop is a scenario error naming controller.mode, an unmet max_convergence request keeps its best "
    "point (exit 4)") {
  try {
    (void)design_of("f16_velocity_body_rate.toml", {{"controller.mode", "\"open_loop\""}});
    FAIL("designed open_loop");
  } catch (const ScenarioError& e) {
    REQUIRE(e.diagnostics().size() == 1);
    CHECK(e.diagnostics().front().key == "controller.mode");
    CHECK(e.diagnostics().front().where.str() == "--set controller.mode");
  }
  // The paper's J = 0.0454 cannot give λmax < 0: the best point (infimum +0.25) is kept, flagged.
  const DesignRow r = design_of("f16_velocity_body_rate.toml",
                                {{"controller.design", "\"max_convergence\""}, {"controller.energy", "0.0454"}});
  CHECK_FALSE(r.feasible);
  CHECK(r.lambda_max_bar == Approx(0.25).epsilon(1e-9));
  REQUIRE_FALSE(r.infeasible.empty());
  try {
    (void)design_warning(r);
    FAIL("no exit 4");
  } catch (const Error& e) {
    CHECK(e.code() == ExitCode::design_infeasible);
    CHECK_THAT(e.what(), Catch::Contains("controller.energy: no gains with J = 0.0454"));
  }
}

TEST_CASE("design CSV: the docs/cli.md columns, in order, and one row") {
  const CsvTable t = design_table(design_of("f16_velocity_body_rate.toml"));
  CHECK(t.str().substr(0, t.str().find('\n')) ==
        "mode,design,gamma,rho_sigma,rho_omega,rho_eta,rho_u,c_sigma_bar,c_omega_bar,c_omega_eps_bar,c_eta_bar,"
        "c_sigma,c_omega,c_omega_eps,c_eta,bound_c_sigma_bar,bound_c_omega_bar,bound_c_omega_eps_bar,lambda_max,"
        "lambda_max_bar,J,feasible,delay_margin_s,crossover_rad_s,limits_met,max_certified_delay_margin_s,"
        "min_certified_crossover_rad_s,min_certified_sample_rate_hz,min_certified_c_omega_bar,min_certified_c_omega,"
        "weight_scale,certified_problem");
  REQUIRE(t.rows().size() == 1);
  CHECK(t.rows().front().at(16) == "inf");  // bound_c_omega_bar
  CHECK(t.rows().front().at(9).empty());    // c_omega_eps_bar: not used by mode 1
}

TEST_CASE("linearize: the CSV holds A, B1, B2 of Eq. (15) exactly as the core computes them") {
  const Scenario s = load_scenario(kScenarios + "f16_velocity_body_rate.toml");
  const nlhinf::Linearization<double> lin = nlhinf::linearize(s.vehicle.body, s.trim.trim);
  const CsvTable t = linearize_table(s);
  REQUIRE(t.rows().size() == 108);
  std::size_t k = 0;
  for (const auto* entry : {&lin.a, &lin.b1, &lin.b2}) {
    const char* name = entry == &lin.a ? "A" : entry == &lin.b1 ? "B1" : "B2";
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j, ++k) {
        const auto& row = t.rows().at(k);
        CHECK(row.at(0) == name);
        CHECK(row.at(1) == std::to_string(i));
        CHECK(row.at(2) == std::to_string(j));
        CHECK(parse(row.at(3)) == (*entry)(i, j));  // shortest round trip: exact
      }
    }
  }
  // A spot check by hand: A[0][4] = S(Sigma0)[0][1] = -W0 = -2, B1[0][0] = 1/m.
  CHECK(t.rows().at(4).at(3) == "-2");
  CHECK(parse(t.rows().at(36).at(3)) == 1.0 / 636.6);
}
