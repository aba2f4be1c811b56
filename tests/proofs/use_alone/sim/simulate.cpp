#include <nlhinf/sim/simulate.hpp>

namespace {
// The smallest system the driver integrates with every method: ClosedLoop's layout (one vehicle
// state, one gust state, one integral) and its attitude hook.
struct Tiny {
  using Scalar = double;
  using State = Eigen::Matrix<double, 3, 1>;
  using Noise = Eigen::Matrix<double, 1, 1>;
  static constexpr int size = 3;
  static constexpr int gust_index = 1;
  static constexpr int gust_size = 1;
  static constexpr int linear_size = 2;
  static void normalize_attitude(State&) noexcept {}
  State derivative(const State& x, const Noise& n) const noexcept {
    return State(-x(0) + x(1), -2 * x(1) + n(0), x(0) * x(0));
  }
  State derivative_without_gust_rows(const State& x, const Noise& n) const noexcept {
    State dx = derivative(x, n);
    dx(1) = 0;
    return dx;
  }
  State trim_state() const noexcept { return State::Zero(); }
};
}  // namespace

[[maybe_unused]] static double use_simulate() {
  double sum = 0;
  for (const nlhinf::sim::Method method : nlhinf::sim::methods) {
    nlhinf::sim::SimulationOptions o;
    o.method = method;
    o.hold = 0.01;
    Tiny::State x(1, 1, 0);
    const auto r = nlhinf::sim::simulate(
        Tiny{}, x, o, [] { return Tiny::Noise(0.5); }, [&](double t, const Tiny::State& y) { sum += t + y.sum(); });
    sum += r.time + double(r.statistics.steps) + double(r.statistics.segments);
  }
  // One method alone: integrate() with its stepper.
  const Tiny loop;
  nlhinf::sim::SimulationOptions o;
  o.method = nlhinf::sim::Method::rk4_hold;
  nlhinf::sim::FixedStepper<Tiny, nlhinf::sim::Rk4Step<Tiny>> stepper(loop, nlhinf::sim::Rk4Step<Tiny>(loop), 4, 1000);
  Tiny::State x(1, 1, 0);
  const auto r = nlhinf::sim::integrate(
      loop, x, nlhinf::sim::schedule_of(loop, o), stepper, [] { return Tiny::Noise(0.5); },
      [&](double t, const Tiny::State& y) { sum += t + y.sum(); });
  return sum + r.time;
}
