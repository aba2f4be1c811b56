#include <nlhinf/core/gains.hpp>

template struct nlhinf::ControlGains<double>;

static_assert(nlhinf::GainSet{true, false, true}.count() == 2, "GainSet is constexpr");
static_assert(nlhinf::ControlGains<double>{1, 2, 3}[2] == 3, "operator[] is constexpr");

namespace nlhinf_use_alone {
template <class S>
void use() {
  const nlhinf::ControlGains<S> g{S(1), S(2), S(3)};
  (void)nlhinf::attitude_gain_eta(g, nlhinf::DesignWeights<S>{});
  (void)nlhinf::validate(g, nlhinf::GainSet{true, true, false});
}
}  // namespace nlhinf_use_alone

template void nlhinf_use_alone::use<double>();
