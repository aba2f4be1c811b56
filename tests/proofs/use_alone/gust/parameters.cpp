#include <nlhinf/gust/parameters.hpp>

namespace nlhinf_use_alone {
template <class S>
void use() {
  (void)nlhinf::validate_scale_length(S(1750));
  (void)nlhinf::validate_intensity(S(21));
  (void)nlhinf::validate_span(S(30));
  (void)nlhinf::validate_sample_time(S(0.01));
  (void)nlhinf::validate_correlation_time(S(1));
}
}  // namespace nlhinf_use_alone

template void nlhinf_use_alone::use<double>();
