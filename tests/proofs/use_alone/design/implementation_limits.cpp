#include <nlhinf/design/implementation_limits.hpp>

namespace nlhinf_use_alone {
void use() {
  const nlhinf::LoopModel model;
  const nlhinf::analysis::LinearLoop<double> loop = nlhinf::linear_loop(model, nlhinf::ControlGains<double>{1, 1, 1});
  (void)nlhinf::zero_order_hold_spectral_radius(loop, 0.01);
  const nlhinf::LoopTiming t = nlhinf::loop_timing(loop, 100.0);
  const nlhinf::ImplementationLimits limits;
  (void)nlhinf::judge(t, limits).met();
  (void)limits.any();
}
}  // namespace nlhinf_use_alone
