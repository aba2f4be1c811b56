#include <nlhinf/sim/sampled_loop.hpp>

// Every registered mode (control/modes.hpp, through the sampled controller), and every gust model.
template class nlhinf::sim::SampledLoop<nlhinf::VelocityBodyRateMode<double>, nlhinf::sim::NoGust<double>>;
template class nlhinf::sim::SampledLoop<nlhinf::VelocityAttitudeMode<double>, nlhinf::sim::DrydenGust<double>>;
template class nlhinf::sim::SampledLoop<nlhinf::HoverMode<double>, nlhinf::sim::GaussMarkovGust<double>>;
template class nlhinf::sim::SampledLoop<nlhinf::HoverVelocityOnlyMode<double>, nlhinf::sim::NoGust<double>>;
template class nlhinf::sim::SampledLoop<nlhinf::OpenLoopMode<double>, nlhinf::sim::NoGust<double>>;
template class nlhinf::sim::ClosedLoop<nlhinf::VelocityBodyRateMode<double>, nlhinf::sim::NoGust<double>>;
template class nlhinf::sim::ClosedLoop<nlhinf::VelocityAttitudeMode<double>, nlhinf::sim::DrydenGust<double>>;
template class nlhinf::sim::ClosedLoop<nlhinf::HoverMode<double>, nlhinf::sim::GaussMarkovGust<double>>;
template class nlhinf::sim::ClosedLoop<nlhinf::HoverVelocityOnlyMode<double>, nlhinf::sim::NoGust<double>>;
template class nlhinf::sim::ClosedLoop<nlhinf::OpenLoopMode<double>, nlhinf::sim::NoGust<double>>;
