#include <nlhinf/core/rigid_body.hpp>

template struct nlhinf::Trim<double>;
template class nlhinf::PerturbationDynamics<double>;
template struct nlhinf::Linearization<double>;

namespace nlhinf_use_alone {
template <class S>
void use() {
  const nlhinf::MassProperties<S> body;
  const nlhinf::Trim<S> trim;
  const nlhinf::Vector3<S> v = nlhinf::Vector3<S>::Ones();
  (void)nlhinf::total_dynamics(body, v, v, v, v);
  (void)nlhinf::trim_force(body, trim);
  (void)nlhinf::trim_moment(body, trim);
  (void)nlhinf::perturbation_dynamics(body, trim, v, v, v, v);
  (void)nlhinf::PerturbationDynamics<S>(body, trim)(v, v, v, v);
  (void)nlhinf::linearize(body, trim);
}
}  // namespace nlhinf_use_alone

template void nlhinf_use_alone::use<double>();
