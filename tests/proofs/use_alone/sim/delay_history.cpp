#include <nlhinf/sim/delay_history.hpp>

template class nlhinf::sim::DelayHistory<double>;

[[maybe_unused]] static double use_delay_history() {
  nlhinf::sim::DelayHistory<double> h(0.01);
  const nlhinf::sim::DelayHistory<double>::Point y = nlhinf::sim::DelayHistory<double>::Point::Ones();
  h.record(0.0, y, y);
  h.record(0.005, y, y);
  return h.at(0.002).sum() + double(h.kept()) + h.delay() + (h.empty() ? 1 : 0);
}
