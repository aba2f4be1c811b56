#include <nlhinf/analysis/margins.hpp>

template struct nlhinf::analysis::LinearLoop<double>;
template struct nlhinf::analysis::LoopMargins<double>;
template struct nlhinf::analysis::MarginOptions<double>;

namespace nlhinf_use_alone {
template <class S>
void use() {
  namespace na = nlhinf::analysis;
  na::LinearLoop<S> loop;
  loop.a = na::LoopStateMatrix<S>::Constant(3, 3, S(-1));
  loop.a.diagonal().array() -= S(2);
  loop.b = na::LoopInputMatrix<S>::Identity(3, na::loop_channels);
  loop.k = -na::LoopGainMatrix<S>::Identity(na::loop_channels, 3);
  loop.delay = S(0.01);
  const na::MarginOptions<S> options;
  (void)na::frequency_response(loop, S(1));
  (void)na::channel_response(loop, 0, S(1));
  (void)na::spectral_abscissa(loop);
  (void)na::frequency_grid(loop, options).next(S(1));
  (void)na::all_channel_delay_margin(loop, options).seconds;
  (void)na::closed_loop_stability(loop, options).stable;
  (void)na::closed_loop_stable(loop);
  (void)na::mu_bounds(na::LoopResponse<S>::Identity().eval()).upper;
  (void)na::channel_margins(loop, 0, options).disk_alpha;
  (void)na::all_channel_margins(loop, options).disk_alpha;
}
}  // namespace nlhinf_use_alone

template void nlhinf_use_alone::use<double>();
template void nlhinf_use_alone::use<float>();
