#include <nlhinf/design/problem.hpp>

namespace nlhinf_use_alone {
void use() {
  const nlhinf::DesignProblem p;
  (void)nlhinf::validate(p);
  (void)p.mode.name();
  (void)nlhinf::has_certificate(p.mode);
  (void)nlhinf::gains_used_by(p.mode).count();
  (void)nlhinf::decision_size(p.mode);
  const nlhinf::DecisionVector d = nlhinf::decision_of(p.mode, nlhinf::gains_of(p.mode, nlhinf::DecisionVector{}.p));
  (void)nlhinf::gain_energy(p.mode, nlhinf::gains_of(p.mode, d.p));
  (void)nlhinf::normalized_design_problem(p.mode, p.body, p.trim, p.weights, 1.0);
}
}  // namespace nlhinf_use_alone
