#include <nlhinf/core/mass_properties.hpp>

template class nlhinf::MassProperties<double>;
template struct nlhinf::InertiaComponents<double>;

static_assert(nlhinf::MassProperties<double>::conditioning_limit() > 0, "conditioning_limit() is constexpr");

namespace nlhinf_use_alone {
template <class S>
void use() {
  const nlhinf::Matrix3<S> im =
      nlhinf::inertia_matrix(nlhinf::InertiaComponents<S>{S(1), S(1), S(1), S(0), S(0), S(0)});
  (void)nlhinf::detail::inverse3(im);
}
}  // namespace nlhinf_use_alone

template void nlhinf_use_alone::use<double>();
