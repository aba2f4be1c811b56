#include <nlhinf/core/cross_product.hpp>

namespace nlhinf_use_alone {
template <class S>
void use() {
  const nlhinf::Vector3<S> k(S(1), S(2), S(3));
  (void)nlhinf::cross_product_matrix(k);
  (void)nlhinf::cross_product_matrix(nlhinf::Vector<S, 6>::Zero().template head<3>());
  (void)nlhinf::cross(k, nlhinf::Vector<S, 6>::Ones().template tail<3>());
}
}  // namespace nlhinf_use_alone

template void nlhinf_use_alone::use<double>();
