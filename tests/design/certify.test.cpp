// design/certify.hpp and design/bounds.hpp: the certification every design carries, and the
// matrix-inequality solution of Sec. VII.D.1.
#include <catch2/catch.hpp>

#include <cmath>

#include <nlhinf/design/bounds.hpp>
#include <nlhinf/design/certify.hpp>
#include <nlhinf/design/max_convergence.hpp>
#include <nlhinf/design/min_energy.hpp>

#include "design/design_fixtures.hpp"

using namespace design_test;
using nlhinf::DesignResult;

TEST_CASE(
    "Certified designs: the HJPDI (Eq. 5 via mode.hjpdi) is negative at 1000 sampled states, and never above "
    "lambda_max |x|^2") {
  for (const DesignProblem& p :
       {f16_mode1(), f16_mode2(), lynx_mode1(), lynx_hover(), lynx_hover(hover_velocity_only())}) {
    for (const DesignResult& r :
         {nlhinf::design_bounds(p, 1.1), nlhinf::design_min_energy(p, -1.0), nlhinf::design_max_convergence(p, 12.0)}) {
      INFO(p.mode.name() << ", solver " << nlhinf::name_of(r.solver));
      REQUIRE(r.feasible);
      CHECK(r.certification.negative_definite);
      CHECK(r.certification.hjpdi_negative);
      CHECK(r.certification.hjpdi_samples == 1000);
      // The certificate bounds the HJPDI by x_cᵀ M x_c ≤ λmax ‖x_c‖² (Eqs. 26-28, 40-42).
      CHECK(r.certification.hjpdi_max_ratio <= r.lambda_max_bar + 1e-9 * std::abs(r.lambda_max_bar));
      CHECK(r.certification.lambda_max == r.lambda_max_bar);
    }
  }
}

TEST_CASE(
    "Certification of the paper's printed gains (0.0356, 0.0281): lambda_max = +0.2674 and the sampled HJPDI is "
    "positive somewhere") {
  const auto c = nlhinf::certify(f16_mode1(), ControlGains<double>{0.0356, 0.0281, 0}, 1000, 1);
  CHECK(c.lambda_max == Approx(0.2674).margin(5e-5));
  CHECK_FALSE(c.negative_definite);
  CHECK_FALSE(c.hjpdi_negative);
  CHECK(c.hjpdi_max_ratio > 0);
}

TEST_CASE(
    "Certification samples are deterministic: the same seed gives the same worst ratio, another seed other states") {
  const ControlGains<double> g{1.0, 4.0, 0};
  const auto a = nlhinf::certify(f16_mode1(), g, 500, 42), b = nlhinf::certify(f16_mode1(), g, 500, 42);
  const auto c = nlhinf::certify(f16_mode1(), g, 500, 43);
  CHECK(a.hjpdi_max_ratio == b.hjpdi_max_ratio);
  CHECK(a.hjpdi_max_ratio != c.hjpdi_max_ratio);
}

TEST_CASE("design_bounds = margin x the analytic bounds in order (Eqs. 30, 43, 49, 53, ERRATA table), certified") {
  const DesignResult m1 = nlhinf::design_bounds(f16_mode1(), 1.1);
  CHECK(m1.gains_bar.c_sigma == Approx(1.1 * 0.81650).epsilon(5e-5));
  CHECK(m1.gains_bar.c_omega == Approx(1.1 * 3.3101).epsilon(5e-5));
  CHECK(m1.feasible);
  const DesignResult m2 = nlhinf::design_bounds(f16_mode2(), 1.1);
  CHECK(m2.gains_bar.c_omega_eps == Approx(1.1 * 3.6276).epsilon(5e-5));
  CHECK(m2.gains_bar.c_omega == Approx(5.7039).epsilon(5e-5));  // 1.1 × Eq. (43c) at those gains
  CHECK(m2.feasible);
  const DesignResult h = nlhinf::design_bounds(lynx_hover(), 1.1);
  CHECK(h.gains_bar.c_omega == Approx(1.1 * 4.0777).epsilon(5e-5));
  CHECK(h.feasible);
  CHECK(nlhinf::design_bounds(f16_mode1(), 1.0).status == nlhinf::DesignStatus::invalid_problem);
}
