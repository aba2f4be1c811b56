#include <nlhinf/core/weights.hpp>

template struct nlhinf::DesignWeights<double>;

namespace nlhinf_use_alone {
template <class S>
void use() {
  (void)nlhinf::validate(nlhinf::DesignWeights<S>{});
  (void)nlhinf::validate_weight(S(1));
}
}  // namespace nlhinf_use_alone

template void nlhinf_use_alone::use<double>();
