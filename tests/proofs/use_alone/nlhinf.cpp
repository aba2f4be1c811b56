#include <nlhinf/nlhinf.hpp>

// The umbrella promises more than its headers need: <Eigen/Geometry>, so that what embedders do
// with the vectors it hands out links with it alone (the core computes its own cross products,
// core/cross_product.hpp). The no-exceptions proof uses the rest of it.
namespace nlhinf_use_alone {
template <class S>
nlhinf::Vector3<S> use() {
  const nlhinf::Vector3<S> v(S(1), S(2), S(3)), w(S(-1), S(0.5), S(2));
  const nlhinf::Quaternion<S> q = nlhinf::quaternion_from_euler(nlhinf::Euler321<S>{S(0.1), S(0.2), S(0.3)});
  const Eigen::Quaternion<S> eigen_q(q(0), q(1), q(2), q(3));  // scalar first, as nlhinf's
  return v.cross(w) + nlhinf::cross(v, w) + eigen_q.toRotationMatrix() * v;
}
}  // namespace nlhinf_use_alone

template nlhinf::Vector3<double> nlhinf_use_alone::use<double>();
