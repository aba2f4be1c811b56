#include <nlhinf/design/bandwidth_limit.hpp>

namespace nlhinf_use_alone {
void use() {
  const nlhinf::DesignProblem p;
  (void)nlhinf::certified_rate_gain_infimum(p);
  const nlhinf::CertifiedBandwidthLimit limit =
      nlhinf::certified_bandwidth_limit(p, nlhinf::ControlGains<double>{1, 1, 1}, nlhinf::LoopModel{}, 0.01);
  (void)nlhinf::least_sample_rate(nlhinf::analysis::LinearLoop<double>{}, limit.max_delay_margin_s, 0.0);
}
}  // namespace nlhinf_use_alone
