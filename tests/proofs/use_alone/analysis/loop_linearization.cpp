#include <nlhinf/analysis/loop_linearization.hpp>
#include <nlhinf/control/velocity_attitude.hpp>
#include <nlhinf/control/velocity_body_rate.hpp>

// The linearization of a law without and with attitude feedback (the two state layouts), for a
// plant with every actuator order.
namespace nlhinf_use_alone {
template <class S>
void use() {
  const nlhinf::MassProperties<S> body;
  const nlhinf::Trim<S> trim;
  const nlhinf::DesignWeights<S> w;
  const nlhinf::ControlGains<S> g{S(1), S(1), S(1)};
  nlhinf::Plant<S> plant = nlhinf::Plant<S>::of(body);
  plant.actuators.time_constant(0) = S(0.1);
  plant.actuators.natural_frequency(3) = S(10);
  plant.actuators.damping(3) = S(0.7);
  plant.delay = S(0.01);
  const auto rate = nlhinf::VelocityBodyRateMode<S>::create(body, trim, w, g);
  const auto attitude = nlhinf::VelocityAttitudeMode<S>::create(body, trim, w, g);
  if (rate.ok()) (void)nlhinf::analysis::linearize_loop(rate.value(), plant).valid();
  if (attitude.ok()) (void)nlhinf::analysis::linearize_loop(attitude.value(), plant).valid();
}
}  // namespace nlhinf_use_alone

template void nlhinf_use_alone::use<double>();
