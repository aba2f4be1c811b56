#include <nlhinf/sim/metrics.hpp>

namespace {
// What MetricsRecorder reads of a loop: performance(x), control(x), attitude(x), sample(x),
// normalization(), mode().weights().gamma.
struct Tiny {
  using Scalar = double;
  using State = Eigen::Matrix<double, 8, 1>;
  struct Performance {
    double h1, h1_bar;
  };
  struct Sample {
    nlhinf::Vector3<double> sigma, omega;
    nlhinf::Quaternion<double> attitude;
    double lyapunov, lyapunov_bar;
    Eigen::Matrix<double, 4, 1> integrals;
  };
  struct Weights {
    double gamma = 2;
  };
  struct Mode {
    [[nodiscard]] Weights weights() const noexcept { return {}; }
  };
  struct Scales {
    [[nodiscard]] double time() const noexcept { return 0.5; }
  };
  [[nodiscard]] Performance performance(const State& x) const noexcept { return {x.norm(), 2 * x.norm()}; }
  [[nodiscard]] nlhinf::Vector6<double> control(const State& x) const noexcept { return x.head<6>(); }
  [[nodiscard]] static nlhinf::Quaternion<double> attitude(const State& x) noexcept { return x.head<4>(); }
  [[nodiscard]] Sample sample(const State& x) const noexcept {
    return {x.head<3>(), x.segment<3>(1), x.head<4>(), x(0), x(1), x.tail<4>()};
  }
  [[nodiscard]] Mode mode() const noexcept { return {}; }
  [[nodiscard]] Scales normalization() const noexcept { return {}; }
};
}  // namespace

template class nlhinf::sim::MetricsRecorder<Tiny>;

[[maybe_unused]] static double use_metrics() {
  const Tiny loop;
  const Tiny::State x = Tiny::State::Ones();
  nlhinf::sim::MetricsRecorder<Tiny> recorder(loop, x);
  recorder.observe(x);
  recorder.observe(1.0, 2.0, 1.0, 3.0, 4.0);
  const nlhinf::sim::Metrics m = recorder.finish(x, 2.0);
  return m.rms_h1 + m.rms_h1_bar + m.l2_gain + m.peak_h1 + m.final_attitude_deg + m.max_quaternion_drift +
         m.peak_force + m.peak_moment + m.dissipation_margin;
}
