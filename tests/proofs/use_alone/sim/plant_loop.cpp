#include <nlhinf/control/modes.hpp>
#include <nlhinf/sim/plant_loop.hpp>

// A continuous law and a sampled controller behind actuators and a delay, and every gust model.
template class nlhinf::sim::PlantLoop<
    nlhinf::sim::ClosedLoop<nlhinf::VelocityBodyRateMode<double>, nlhinf::sim::NoGust<double>>>;
template class nlhinf::sim::PlantLoop<
    nlhinf::sim::ClosedLoop<nlhinf::VelocityAttitudeMode<double>, nlhinf::sim::DrydenGust<double>>>;
template class nlhinf::sim::PlantLoop<
    nlhinf::sim::SampledLoop<nlhinf::HoverMode<double>, nlhinf::sim::GaussMarkovGust<double>>>;
