// design/max_convergence.hpp (Sec. VII.D.3): minimize lambda_max subject to J = E — against
// independent references, with a neighbour check, and the paper's J = 0.0454 taken literally.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include <nlhinf/design/max_convergence.hpp>
#include <nlhinf/design/min_energy.hpp>

#include "design/design_fixtures.hpp"

using namespace design_test;
using nlhinf::DesignResult;
using nlhinf::DesignStatus;

namespace {

/// 1e-4 relative (the issue), on the scale max(1, |I_min|): I_min crosses 0 as E grows.
bool agrees(double value, double reference) {
  return std::abs(value - reference) <= 1e-4 * std::max(1.0, std::abs(reference));
}

}  // namespace

TEST_CASE(
    "max_convergence, F-16 and Lynx velocity + body rate: I_min within 1e-4 of a grid + golden-section search on the "
    "circle J = E") {
  for (const DesignProblem& p : {f16_mode1(), lynx_mode1()}) {
    for (double energy : {0.0454, 1.0, 2.4, 4.0, 9.0, 20.0}) {
      INFO("mode 1, E = " << energy);
      const DesignResult r = nlhinf::design_max_convergence(p, energy);
      const double reference = mode1_max_convergence_oracle(p, energy);
      CHECK(agrees(r.lambda_max_bar, reference));
      CHECK(r.lambda_max_bar <= reference + 1e-10 * std::max(1.0, std::abs(reference)));  // not worse
      CHECK(r.J == Approx(energy).epsilon(1e-12));
      CHECK(r.target_met);
      CHECK(r.feasible == (r.lambda_max_bar < 0));
      CHECK(r.status == (r.feasible ? DesignStatus::ok : DesignStatus::infeasible));
      if (r.feasible) CHECK(r.certification.hjpdi_negative);
    }
  }
}

TEST_CASE(
    "max_convergence, velocity + attitude and hover: I_min within 1e-4 of the least t whose minimum energy (Eq. 42) is "
    "E^2") {
  for (const DesignProblem& p : {f16_mode2(), lynx_mode2(), lynx_hover()}) {
    for (double energy : {0.0454, 1.0, 4.0, 6.0, 9.0, 20.0}) {
      INFO(p.mode.name() << ", E = " << energy);
      const DesignResult r = nlhinf::design_max_convergence(p, energy);
      CHECK(agrees(r.lambda_max_bar, attitude_max_convergence_oracle(p, energy)));
      CHECK(r.J == Approx(energy).epsilon(1e-12));
      CHECK(r.feasible == (r.lambda_max_bar < 0));
    }
  }
}

TEST_CASE("max_convergence, hover velocity loop only: C_sigma = E and lambda_max = 1/4 - k E^2 (A11)") {
  const DesignResult r = nlhinf::design_max_convergence(lynx_hover(hover_velocity_only()), 2.0);
  CHECK(r.solver == nlhinf::DesignSolver::closed_form);
  CHECK(r.gains_bar.c_sigma == 2.0);
  CHECK(r.lambda_max_bar == Approx(0.25 - 0.375 * 4.0).epsilon(1e-15));
  CHECK(r.feasible);
}

TEST_CASE("max_convergence, neighbour check: no point of the sphere J = E near the optimum has a lower lambda_max") {
  for (const DesignProblem& p : {f16_mode1(), lynx_mode1(), f16_mode2(), lynx_hover()}) {
    const double energy = 9.0;
    const DesignResult r = nlhinf::design_max_convergence(p, energy);
    REQUIRE(r.feasible);
    const nlhinf::DecisionVector x = nlhinf::decision_of(p.mode, r.gains_bar);
    const int n = nlhinf::decision_size(p.mode);
    nlhinf::detail::SplitMix64 rng(5);
    for (int k = 0; k < 100; ++k) {
      nlhinf::DecisionVector q = x;
      double norm = 0;
      for (int i = 0; i < n; ++i) {
        q.p[i] += 1e-3 * energy * rng.symmetric_unit();
        norm += q.p[i] * q.p[i];
      }
      for (int i = 0; i < n; ++i) q.p[i] *= energy / std::sqrt(norm);  // back onto J = E
      const double neighbour = nlhinf::certificate_lambda_max(p, nlhinf::gains_of(p.mode, q.p));
      CHECK(neighbour >= r.lambda_max_bar - 1e-12 * std::abs(r.lambda_max_bar));
    }
  }
}

TEST_CASE(
    "max_convergence at the paper's J = 0.0454 (F-16 mode 1, literal Eq. 28): infeasible, the infimum lambda_max_bar = "
    "+0.25 approached as C_sigma -> 0, not -47.49") {
  const DesignResult r = nlhinf::design_max_convergence(f16_mode1(), 0.0454);
  CHECK(r.status == DesignStatus::infeasible);
  CHECK_FALSE(r.feasible);
  CHECK(r.target_met);  // J = 0.0454 holds; λmax < 0 does not
  CHECK(r.lambda_max_bar == Approx(0.25).epsilon(1e-9));
  CHECK(r.lambda_max_bar >= 0.25);  // M11 = (1/4 − 3/8 C̄σ²) I3 and the coupling keep it there
  CHECK(r.at_floor[0]);
  CHECK_FALSE(r.at_floor[1]);
  CHECK(r.gains_bar.c_omega == Approx(0.0454).epsilon(1e-12));
  CHECK_FALSE(r.certification.hjpdi_negative);  // the HJPDI is positive at some sampled states
  // λmax < 0 needs J above the minimum-energy J at β → 0 (≈ 2.30), fifty times the paper's J.
  const DesignResult threshold = nlhinf::design_min_energy(f16_mode1(), 0.0);
  CHECK(threshold.J == Approx(2.3006).margin(1e-4));
  CHECK(nlhinf::design_max_convergence(f16_mode1(), 0.999 * threshold.J).lambda_max_bar > 0);
  CHECK(nlhinf::design_max_convergence(f16_mode1(), 1.001 * threshold.J).lambda_max_bar < 0);
}

TEST_CASE("min_energy and max_convergence are dual: I_min(J_min(beta)) = beta") {
  for (const DesignProblem& p : {f16_mode1(), f16_mode2(), lynx_hover()}) {
    for (double beta : {-0.1, -11.78}) {
      const DesignResult e = nlhinf::design_min_energy(p, beta);
      const DesignResult c = nlhinf::design_max_convergence(p, e.J);
      CHECK(c.lambda_max_bar == Approx(beta).epsilon(1e-7));
    }
  }
}

TEST_CASE("max_convergence is deterministic, and refuses invalid requests") {
  const DesignResult a = nlhinf::design_max_convergence(f16_mode1(), 4.0),
                     b = nlhinf::design_max_convergence(f16_mode1(), 4.0);
  CHECK(std::memcmp(&a.gains_bar, &b.gains_bar, sizeof a.gains_bar) == 0);
  CHECK(std::memcmp(&a.lambda_max_bar, &b.lambda_max_bar, sizeof(double)) == 0);
  CHECK(nlhinf::design_max_convergence(f16_mode1(), 0.0).status == DesignStatus::invalid_problem);
  CHECK(nlhinf::design_max_convergence(f16_mode1(), -1.0).status == DesignStatus::invalid_problem);
  CHECK(nlhinf::design_max_convergence(f16_mode1(), INFINITY).status == DesignStatus::invalid_problem);
  DesignProblem p = lynx_hover();
  p.weights.rho_u = 3.0;  // γ = 2 ≤ ρu
  const DesignResult r = nlhinf::design_max_convergence(p, 1.0);
  CHECK(r.status == DesignStatus::invalid_problem);
  CHECK(r.problem_status == nlhinf::Status::gamma_not_above_rho_u);
}
