#include <nlhinf/sim/exponential_rk4.hpp>

namespace {
// The smallest system with ClosedLoop's layout: one vehicle state, one gust state, no quadrature.
struct Tiny {
  using Scalar = double;
  using State = Eigen::Matrix<double, 2, 1>;
  using Noise = Eigen::Matrix<double, 1, 1>;
  static constexpr int size = 2;
  static constexpr int gust_index = 1;
  static constexpr int gust_size = 1;
  State derivative(const State& x, const Noise& n) const noexcept { return State(-50 * x(0) + x(1), -x(1) + n(0)); }
  State initial_state(const nlhinf::Vector3<double>&, const nlhinf::Vector3<double>&,
                      const nlhinf::Quaternion<double>&) const noexcept {
    return State::Zero();
  }
};
}  // namespace

[[maybe_unused]] static double use_exponential_rk4() {
  const auto etd = nlhinf::sim::ExponentialRk4<Tiny>::create(Tiny{}, 0.01);
  const Tiny::State y = etd.value.step(Tiny::State(1, 1), Tiny::Noise(0.5));
  return y.sum() + (etd.ok() ? 1 : 0);
}
