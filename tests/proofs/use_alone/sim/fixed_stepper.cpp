#include <nlhinf/sim/fixed_stepper.hpp>

namespace {
// The smallest loop both steps take: ClosedLoop's layout (one vehicle state, one gust state, one
// integral).
struct Tiny {
  using Scalar = double;
  using State = Eigen::Matrix<double, 3, 1>;
  using Noise = Eigen::Matrix<double, 1, 1>;
  static constexpr int size = 3;
  static constexpr int gust_index = 1;
  static constexpr int gust_size = 1;
  static constexpr int linear_size = 2;
  State derivative(const State& x, const Noise& n) const noexcept {
    return State(-30 * x(0) + x(1), -x(1) + n(0), x(0) * x(0));
  }
  State derivative_without_gust_rows(const State& x, const Noise& n) const noexcept {
    State dx = derivative(x, n);
    dx(1) = 0;
    return dx;
  }
  State trim_state() const noexcept { return State::Zero(); }
};
}  // namespace

template class nlhinf::sim::Rk4Step<Tiny>;
template class nlhinf::sim::ExponentialStep<Tiny>;
template class nlhinf::sim::FixedStepper<Tiny, nlhinf::sim::Rk4Step<Tiny>>;
template class nlhinf::sim::FixedStepper<Tiny, nlhinf::sim::ExponentialStep<Tiny>>;

[[maybe_unused]] static double use_fixed_stepper() {
  const Tiny loop;
  double sum = 0;
  auto sink = [&](double t, const Tiny::State& y) { sum += t + y.sum(); };
  nlhinf::sim::Segment s;
  s.end = 0.01;
  s.interior_end = 1;
  const std::vector<double> outputs{0.005};
  Tiny::State x(1, 1, 0);
  nlhinf::sim::FixedStepper<Tiny, nlhinf::sim::Rk4Step<Tiny>> rk4(loop, nlhinf::sim::Rk4Step<Tiny>(loop), 4, 100);
  sum += rk4.advance(x, Tiny::Noise(0.5), s, outputs, 1e-12, sink).time + double(rk4.statistics().steps);
  const auto step = nlhinf::sim::ExponentialStep<Tiny>::create(loop, 0.0025, false);
  if (!step.ok()) return 0;
  nlhinf::sim::FixedStepper<Tiny, nlhinf::sim::ExponentialStep<Tiny>> etd(loop, step.value(), 4, 100);
  sum += etd.advance(x, Tiny::Noise(0.5), s, outputs, 1e-12, sink).time + double(etd.statistics().rhs_evaluations);
  return sum;
}
