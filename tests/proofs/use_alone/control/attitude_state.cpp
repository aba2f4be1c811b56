#include <nlhinf/control/attitude_state.hpp>

static_assert(nlhinf::AttitudeStateLayout::size == 10, "x = [sigma; epsilon; eta; omega]");

namespace nlhinf_use_alone {
template <class S>
void use() {
  const nlhinf::Vector<S, 10> x = nlhinf::attitude_state(nlhinf::Deviation<S>{});
  (void)nlhinf::attitude_state_deviation(x);
  (void)nlhinf::attitude_of(x);
  (void)nlhinf::attitude_certificate_coordinates(x);
  (void)nlhinf::attitude_state_dynamics(nlhinf::MassProperties<S>(), nlhinf::Trim<S>{}, x,
                                        nlhinf::Vector6<S>::Zero().eval());
}
}  // namespace nlhinf_use_alone

template void nlhinf_use_alone::use<double>();
