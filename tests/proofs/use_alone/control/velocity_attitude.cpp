#include <nlhinf/control/velocity_attitude.hpp>

template class nlhinf::VelocityAttitudeMode<double>;
template struct nlhinf::ModeProperties<nlhinf::VelocityAttitudeMode<double>>;
