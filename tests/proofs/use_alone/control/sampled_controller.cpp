#include <nlhinf/control/sampled_controller.hpp>

template struct nlhinf::SaturationLimits<double>;
template struct nlhinf::Measurement<double>;
template struct nlhinf::Command<double>;
template class nlhinf::SampledController<nlhinf::VelocityBodyRateMode<double>>;
template class nlhinf::SampledController<nlhinf::VelocityAttitudeMode<double>>;
template class nlhinf::SampledController<nlhinf::HoverMode<double>>;
template class nlhinf::SampledController<nlhinf::HoverVelocityLoop<double>>;
template class nlhinf::SampledController<nlhinf::HoverAttitudeLoop<double>>;
