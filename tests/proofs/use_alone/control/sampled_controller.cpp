#include <nlhinf/control/sampled_controller.hpp>

template struct nlhinf::SaturationLimits<double>;
template struct nlhinf::Measurement<double>;
template struct nlhinf::Command<double>;
// Every registered mode (control/modes.hpp).
template class nlhinf::SampledController<nlhinf::VelocityBodyRateMode<double>>;
template class nlhinf::SampledController<nlhinf::VelocityAttitudeMode<double>>;
template class nlhinf::SampledController<nlhinf::HoverMode<double>>;
template class nlhinf::SampledController<nlhinf::HoverVelocityOnlyMode<double>>;
template class nlhinf::SampledController<nlhinf::OpenLoopMode<double>>;

namespace nlhinf_use_alone {
template <class S>
void use() {
  const nlhinf::ControllerStatus status;
  (void)status.clean();
  (void)status.saturated(0);
  (void)status.any_saturated();
  (void)status.rejected();
  (void)status.renormalized();
  (void)nlhinf::SaturationLimits<S>::unlimited().is_unlimited();
  (void)nlhinf::SaturationLimits<S>{}.validate();
  (void)nlhinf::Command<S>{}.stacked();
}
}  // namespace nlhinf_use_alone

template void nlhinf_use_alone::use<double>();
