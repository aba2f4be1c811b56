// design/problem.hpp over the mode registry: which modes a design applies to (those with a
// certificate), the refusal of the one that has none (the open loop), and every design run on
// every registered mode with a certificate.
#include <catch2/catch.hpp>

#include <cmath>

#include <nlhinf/design.hpp>

#include "design/design_fixtures.hpp"

using namespace design_test;
using nlhinf::DesignResult;
using nlhinf::DesignStatus;
using nlhinf::Status;

namespace {

/// A problem for any registered mode, from a trim its Sec. III allows: the F-16 of Sec. VII.C
/// (any trim), the same with Ω0 = 0 (zero_body_rate), the Lynx in hover (hover).
DesignProblem problem_for(ModeId mode) {
  const nlhinf::TrimRequirement requirement = nlhinf::visit_mode(mode, [](auto tag) {
    using M = typename decltype(tag)::template type<double>;
    return nlhinf::ModeProperties<M>::trim;
  });
  switch (requirement) {
    case nlhinf::TrimRequirement::any: return problem(mode, f16_body(), trim_of(500, 20, 2, 0.1, 0.1, 0.1), 500);
    case nlhinf::TrimRequirement::zero_body_rate: return problem(mode, f16_body(), trim_of(500, 20, 2, 0, 0, 0), 500);
    case nlhinf::TrimRequirement::hover: break;
  }
  return problem(mode, lynx_body(), trim_of(0, 0, 0, 0, 0, 0), 715);
}

}  // namespace

TEST_CASE(
    "validate(DesignProblem) refuses the open loop (mode_without_certificate), and every design returns "
    "invalid_problem for it") {
  const auto found = ModeId::find("open_loop");
  REQUIRE(found.has_value());
  const ModeId open_loop = *found;
  CHECK(open_loop == ModeId::of<nlhinf::OpenLoopMode>());
  CHECK_FALSE(nlhinf::has_certificate(open_loop));
  CHECK(nlhinf::decision_size(open_loop) == 0);

  DesignProblem p = f16_mode1();  // a valid problem of mode 1, the mode swapped for the open loop
  REQUIRE(nlhinf::validate(p) == Status::ok);
  p.mode = open_loop;
  CHECK(nlhinf::validate(p) == Status::mode_without_certificate);
  // normalized_design_problem checks the same.
  const auto normalized = nlhinf::normalized_design_problem(open_loop, f16_body(), trim_of(500, 20, 2, 0.1, 0.1, 0.1),
                                                            DesignWeightsd{}, 500);
  CHECK(normalized.status() == Status::mode_without_certificate);

  for (const DesignResult& r :
       {nlhinf::design_bounds(p, 1.1), nlhinf::design_min_energy(p, -1.0), nlhinf::design_max_convergence(p, 12.0)}) {
    CHECK(r.status == DesignStatus::invalid_problem);
    CHECK(r.problem_status == Status::mode_without_certificate);
    CHECK(r.solver == nlhinf::DesignSolver::none);
    CHECK_FALSE(r.feasible);
  }
  // No certificate to evaluate: NaN, not a number that could pass for one.
  CHECK(std::isnan(nlhinf::certificate_lambda_max(p, ControlGains<double>{1, 1, 1})));
  const nlhinf::Certification c = nlhinf::certify(p, ControlGains<double>{1, 1, 1}, 100, 1);
  CHECK(std::isnan(c.lambda_max));
  CHECK_FALSE(c.negative_definite);
  CHECK(c.hjpdi_samples == 0);
  const double gains[3] = {1, 1, 1};
  CHECK(std::isnan(nlhinf::certificate_groups(p, gains).lambda_max()));
}

TEST_CASE(
    "Every registered mode with a certificate is designed by design_bounds, design_min_energy and "
    "design_max_convergence, certified") {
  int designed = 0;
  for (std::size_t i = 0; i < ModeId::count(); ++i) {
    const ModeId mode = ModeId::at(i);
    INFO("mode " << mode.name());
    CHECK(ModeId::find(mode.name()) == mode);
    if (!nlhinf::has_certificate(mode)) continue;
    ++designed;
    const DesignProblem p = problem_for(mode);
    REQUIRE(nlhinf::validate(p) == Status::ok);
    // The decision vector is the gains of the mode's GainSet, in the order Cσ, Cω, Cωε.
    const nlhinf::GainSet used = nlhinf::gains_used_by(mode);
    CHECK(nlhinf::decision_size(mode) == used.count());
    CHECK(used.count() > 0);
    const ControlGains<double> g = nlhinf::gains_of(mode, nlhinf::DecisionVector{{2.0, 3.0, 5.0}}.p);
    for (int j = 0; j < 3; ++j) CHECK((g[j] != 0) == used.uses(j));
    const nlhinf::DecisionVector back = nlhinf::decision_of(mode, g);
    CHECK(nlhinf::gains_of(mode, back.p)[0] == g[0]);
    CHECK(nlhinf::gain_energy(mode, g) == Approx(std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2])).epsilon(1e-15));

    const double beta = -1.0, energy = 12.0;
    const DesignResult bounds = nlhinf::design_bounds(p, 1.1);
    const DesignResult least_energy = nlhinf::design_min_energy(p, beta);
    const DesignResult fastest = nlhinf::design_max_convergence(p, energy);
    for (const DesignResult* r : {&bounds, &least_energy, &fastest}) {
      INFO("solver " << nlhinf::name_of(r->solver));
      CHECK(r->status == DesignStatus::ok);
      CHECK(r->feasible);
      CHECK(r->certification.negative_definite);
      CHECK(r->certification.hjpdi_negative);
      CHECK(r->certification.lambda_max == r->lambda_max_bar);
      for (int j = 0; j < 3; ++j) CHECK((r->gains_bar[j] > 0) == used.uses(j));  // unused gains stay 0
    }
    CHECK(least_energy.lambda_max_bar == Approx(beta).epsilon(1e-9));
    CHECK(fastest.J == Approx(energy).epsilon(1e-12));
    // The optima are no worse than the bounds solution (at its λmax, resp. its J).
    CHECK(nlhinf::design_min_energy(p, bounds.lambda_max_bar).J <= bounds.J * (1 + 1e-9));
    CHECK(nlhinf::design_max_convergence(p, bounds.J).lambda_max_bar <=
          bounds.lambda_max_bar + 1e-9 * std::abs(bounds.lambda_max_bar));
  }
  CHECK(designed >= 4);  // velocity_body_rate, velocity_attitude, hover, hover_velocity_only
}
