#include <nlhinf/sim/cvode_integrator.hpp>

namespace {
struct Decay {
  using Scalar = double;
  using State = Eigen::Matrix<double, 2, 1>;
  using Noise = Eigen::Matrix<double, 1, 1>;
  State derivative(const State& x, const Noise& n) const noexcept { return State(-x(0) + n(0), -2 * x(1)); }
};
}  // namespace

template class nlhinf::sim::CvodeIntegrator<Decay>;
template class nlhinf::sim::CvodeStepper<Decay>;

[[maybe_unused]] static double use_cvode() {
  const Decay system;
  double sum = 0;
  for (const auto method : {nlhinf::sim::CvodeMethod::adams, nlhinf::sim::CvodeMethod::bdf}) {
    nlhinf::sim::CvodeIntegrator<Decay> integrator(system, nlhinf::sim::CvodeOptions{}, method);
    Decay::State x(1, 1);
    if (!integrator.restart(0, x, Decay::Noise(0.5)).ok()) return 0;
    const nlhinf::sim::CvodeReport r = integrator.step(0.1);
    (void)integrator.interpolate(0.09, x);
    integrator.state(x);
    sum += x.sum() + r.time + double(integrator.statistics().steps);
  }
  nlhinf::sim::CvodeStepper<Decay> stepper(system, nlhinf::sim::CvodeOptions{}, nlhinf::sim::CvodeMethod::adams);
  if (!stepper.setup().ok()) return 0;
  Decay::State x(1, 1);
  nlhinf::sim::Segment s;
  s.end = 0.1;
  const std::vector<double> outputs{0.05};
  s.interior_end = 1;
  auto sink = [&](double t, const Decay::State& y) { sum += t + y.sum(); };
  const nlhinf::sim::StepReport r = stepper.advance(x, Decay::Noise(0.5), s, outputs, 1e-12, sink);
  return sum + r.time + double(stepper.statistics().steps);
}
