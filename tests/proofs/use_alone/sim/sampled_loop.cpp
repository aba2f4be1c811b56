#include <nlhinf/sim/sampled_loop.hpp>

template class nlhinf::sim::SampledLoop<nlhinf::sim::VelocityBodyRateLaw<double>, nlhinf::sim::NoGust<double>>;
template class nlhinf::sim::SampledLoop<nlhinf::sim::VelocityAttitudeLaw<double>, nlhinf::sim::NoGust<double>>;
template class nlhinf::sim::SampledLoop<nlhinf::sim::HoverLaw<double>, nlhinf::sim::NoGust<double>>;
template class nlhinf::sim::SampledLoop<nlhinf::sim::HoverVelocityOnlyLaw<double>, nlhinf::sim::NoGust<double>>;
