#include <nlhinf/sim/simulate.hpp>

namespace {
struct Decay {
  using Scalar = double;
  using State = Eigen::Matrix<double, 2, 1>;
  using Noise = Eigen::Matrix<double, 1, 1>;
  static void normalize_attitude(State&) noexcept {}
  State derivative(const State& x, const Noise& n) const noexcept { return State(-x(0) + n(0), -2 * x(1)); }
};
}  // namespace

[[maybe_unused]] static double use_simulate() {
  double sum = 0;
  for (const auto method : {nlhinf::sim::Method::adams, nlhinf::sim::Method::bdf, nlhinf::sim::Method::rk4_hold}) {
    nlhinf::sim::SimulationOptions o;
    o.method = method;
    o.hold = 0.01;
    Decay::State x(1, 1);
    const auto r = nlhinf::sim::simulate(
        Decay{}, x, o, [] { return Decay::Noise(0.5); }, [&](double t, const Decay::State& y) { sum += t + y.sum(); });
    sum += r.time + double(r.statistics.steps) + double(nlhinf::sim::output_times(1, 0.1).size());
  }
  return sum;
}
