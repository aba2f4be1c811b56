#include <nlhinf/design.hpp>

namespace nlhinf_use_alone {
// The umbrella of nlhinf::design: the three designs and the certification, for every registered
// mode (odr-used, so the NLopt calls must link against nlhinf::design).
void use() {
  for (std::size_t i = 0; i < nlhinf::ModeId::count(); ++i) {
    nlhinf::DesignProblem p;
    p.mode = nlhinf::ModeId::at(i);
    (void)nlhinf::design_bounds(p, 1.1).feasible;
    (void)nlhinf::design_min_energy(p, -1.0).feasible;
    (void)nlhinf::design_max_convergence(p, 1.0).feasible;
    (void)nlhinf::certify(p, nlhinf::ControlGains<double>{1, 1, 1}, 10, 1).lambda_max;
    const double gains[3] = {1, 1, 1};
    (void)nlhinf::certificate_groups(p, gains).lambda_max();
  }
}
}  // namespace nlhinf_use_alone
