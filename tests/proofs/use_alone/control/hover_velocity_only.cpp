#include <nlhinf/control/hover_velocity_only.hpp>

template class nlhinf::HoverVelocityOnlyMode<double>;
template struct nlhinf::ModeProperties<nlhinf::HoverVelocityOnlyMode<double>>;
