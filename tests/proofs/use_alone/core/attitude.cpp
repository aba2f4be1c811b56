#include <nlhinf/core/attitude.hpp>

template struct nlhinf::Euler321<double>;

namespace nlhinf_use_alone {
template <class S>
void use() {
  const nlhinf::Euler321<S> e{S(0.1), S(0.2), S(0.3)};
  const nlhinf::Quaternion<S> q = nlhinf::quaternion_from_euler(e);
  const nlhinf::Vector3<S> w(S(1), S(2), S(3));
  (void)nlhinf::identity_quaternion<S>();
  (void)nlhinf::euler_from_quaternion(q);
  (void)nlhinf::direction_cosine_matrix(e);
  (void)nlhinf::geodesic_distance(nlhinf::direction_cosine_matrix(q));
  (void)nlhinf::quaternion_rate(q, w);
  (void)nlhinf::geodesic_distance(q);
  (void)nlhinf::normalize_quaternion(q);
  (void)nlhinf::quaternion_from_euler_degrees(w);
}
}  // namespace nlhinf_use_alone

template void nlhinf_use_alone::use<double>();
