#include <nlhinf/sim/gust_models.hpp>

template class nlhinf::sim::NoGust<double>;
template class nlhinf::sim::DrydenGust<double>;
template class nlhinf::sim::GaussMarkovGust<double>;

namespace nlhinf_use_alone {
template <class S>
S use() {
  nlhinf::sim::NoGust<S> none;
  auto quiet = none.noise_source(1);
  (void)quiet.next();
  const auto dryden =
      nlhinf::DrydenFilter<S>::create(nlhinf::DrydenParameters<S>{S(500), S(1750), S(21), S(30)}, S(0.01));
  if (!dryden.ok()) return S(0);
  const nlhinf::sim::DrydenGust<S> gust(dryden.value());
  auto source = gust.noise_source(7, 2);
  using GustState = typename nlhinf::sim::DrydenGust<S>::State;
  return source.next().sum() + gust.gust_velocities(GustState::Zero()).sum();
}
}  // namespace nlhinf_use_alone

template double nlhinf_use_alone::use<double>();
