#include <nlhinf/control/velocity_body_rate.hpp>

template class nlhinf::VelocityBodyRateMode<double>;
template struct nlhinf::ModeProperties<nlhinf::VelocityBodyRateMode<double>>;
