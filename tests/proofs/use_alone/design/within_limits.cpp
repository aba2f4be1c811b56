#include <nlhinf/design/within_limits.hpp>

namespace nlhinf_use_alone {
void use() {
  const nlhinf::LimitedProblem p;
  (void)nlhinf::design_min_gamma(p);
  (void)nlhinf::design_max_performance(p);
}
}  // namespace nlhinf_use_alone
