#include <nlhinf/control/velocity_rate_state.hpp>

namespace nlhinf_use_alone {
template <class S>
void use() {
  const nlhinf::MassProperties<S> body;
  const nlhinf::Vector6<S> x = nlhinf::velocity_rate_state(nlhinf::Deviation<S>{});
  (void)nlhinf::velocity_rate_deviation(x);
  (void)nlhinf::velocity_rate_dynamics(body, nlhinf::Trim<S>{}, x, x);
  (void)nlhinf::velocity_rate_input_matrix(body);
}
}  // namespace nlhinf_use_alone

template void nlhinf_use_alone::use<double>();
