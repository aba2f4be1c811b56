#include <nlhinf/core/plant.hpp>

template struct nlhinf::Actuators<double>;
template struct nlhinf::Plant<double>;

namespace nlhinf_use_alone {
template <class S>
void use() {
  static_assert(nlhinf::is_valid_plant_scale(S(1)) && nlhinf::is_valid_lag(S(0)), "the rules are constexpr");
  (void)nlhinf::is_valid_actuator_frequency(S(1));
  (void)nlhinf::is_valid_actuator_damping(S(1));
  const nlhinf::Plant<S> plant = nlhinf::Plant<S>::of(nlhinf::MassProperties<S>());
  (void)plant.actuators.order(0);
  (void)plant.actuators.state_count();
  (void)plant.actuators.ideal();
  (void)plant.actuators.valid();
}
}  // namespace nlhinf_use_alone

template void nlhinf_use_alone::use<double>();
template void nlhinf_use_alone::use<float>();
