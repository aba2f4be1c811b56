#include <nlhinf/control/gain_bounds.hpp>

namespace nlhinf_use_alone {
template <class S>
void use() {
  const nlhinf::DesignWeights<S> w;
  (void)nlhinf::attitude_gain_bound(w);
  (void)nlhinf::velocity_gain_bound(nlhinf::MassProperties<S>(), w);
}
}  // namespace nlhinf_use_alone

template void nlhinf_use_alone::use<double>();
