#include <nlhinf/control/hover.hpp>

template class nlhinf::HoverAttitudeLoop<double>;
template class nlhinf::HoverVelocityLoop<double>;
template class nlhinf::HoverMode<double>;
template struct nlhinf::ModeProperties<nlhinf::HoverMode<double>>;
