#include <nlhinf/sim/exponential_rk4.hpp>

namespace {
// The smallest system with ClosedLoop's layout: one vehicle state, one gust state, one integral.
struct Tiny {
  using Scalar = double;
  using State = Eigen::Matrix<double, 3, 1>;
  using Noise = Eigen::Matrix<double, 1, 1>;
  static constexpr int size = 3;
  static constexpr int gust_index = 1;
  static constexpr int gust_size = 1;
  static constexpr int linear_size = 2;
  State derivative(const State& x, const Noise& n) const noexcept {
    return State(-50 * x(0) + x(1), -x(1) + n(0), x(0) * x(0));
  }
  State derivative_without_gust_rows(const State& x, const Noise& n) const noexcept {
    State dx = derivative(x, n);
    dx(1) = 0;
    return dx;
  }
  State trim_state() const noexcept { return State::Zero(); }
};
}  // namespace

template class nlhinf::sim::ExponentialRk4<Tiny>;
template struct nlhinf::sim::ExponentialBlock<double, 2>;

[[maybe_unused]] static double use_exponential_rk4() {
  double sum = 0;
  for (const bool gust_quadrature : {false, true}) {
    const auto etd = nlhinf::sim::ExponentialRk4<Tiny>::create(Tiny{}, 0.01, gust_quadrature);
    if (!etd.ok()) return 0;
    const nlhinf::sim::ExponentialRk4<Tiny>& e = etd.value();
    const Tiny::State y = e.step(Tiny::State(1, 1, 0), Tiny::Noise(0.5));
    const auto c = e.coefficients(0.005);
    sum += y.sum() + e.step(y, Tiny::Noise(0.5), c).sum() + e.step_with_gust_quadrature(y, Tiny::Noise(0.5), c).sum() +
           e.remainder(y, Tiny::Noise(0.5)).sum() + e.step_size() + e.rhs_per_step();
  }
  return sum;
}
