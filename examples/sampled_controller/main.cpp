// Flight-software use of nlhinf: the F-16 velocity + body-rate controller of Sec. IV (Eq. 31) as
// a sampled-data controller, with a design the certificate allows at the rate it runs. The paper's
// certificate (M of Eq. 28, normalized problem) forces every certified design at this trim to a
// roll-loop crossover above 446 rad/s (docs/gain-design.md#the-price-of-the-certificate): no
// certified design is stable behind a 100 Hz zero-order hold, and any needs more than 223 Hz. So
// this loop runs at 400 Hz with the design `nlhinf design data/scenarios/f16_certified_400hz.toml`
// prints: design = "max_performance" under sample_rate = 400 and min_delay_margin = 0.002 —
// certified (lambda_max_bar < 0) with the weights scaled by 0.4567, stable behind the 400 Hz hold
// with 3.25 ms of delay margin. Everything the loop needs is loaded once from plain numbers (mass
// properties, trim, weights, those gains, actuator limits); the loop itself then only calls
// update() every 2.5 ms: noexcept, no heap, O(1). A plant model (Eq. 14, integrated with RK4 over
// each hold) stands in for the vehicle, and a sensor fault (a NaN) is injected once to show that
// it is rejected.
//
// Exit status 0 when the loop converged, the limits held, the fault was rejected and the design is
// certified; 1 otherwise.
#include <nlhinf/nlhinf.hpp>

#include <cmath>
#include <cstdio>

namespace {

using namespace nlhinf;
using V3 = Vector3<double>;

/// The vehicle between two samples: Eq. (14) about the trim (PerturbationDynamics) under the held
/// command, RK4 in `steps` steps.
struct SimulatedVehicle {
  PerturbationDynamics<double> eq14;
  V3 sigma = V3::Zero(), omega = V3::Zero();  // deviations from trim

  void advance(const Command<double>& u, double dt, int steps) {
    const double h = dt / steps;
    for (int i = 0; i < steps; ++i) {
      const auto f = [&](const V3& s, const V3& w) { return eq14(s, w, u.force, u.moment); };
      const RigidBodyRates<double> k1 = f(sigma, omega);
      const RigidBodyRates<double> k2 = f(sigma + h / 2 * k1.velocity, omega + h / 2 * k1.body_rate);
      const RigidBodyRates<double> k3 = f(sigma + h / 2 * k2.velocity, omega + h / 2 * k2.body_rate);
      const RigidBodyRates<double> k4 = f(sigma + h * k3.velocity, omega + h * k3.body_rate);
      sigma += h / 6 * (k1.velocity + 2 * k2.velocity + 2 * k3.velocity + k4.velocity);
      omega += h / 6 * (k1.body_rate + 2 * k2.body_rate + 2 * k3.body_rate + k4.body_rate);
    }
  }
  /// What the sensors read: total velocity and rate (the attitude is not used by this mode).
  [[nodiscard]] Measurementd measure() const {
    Measurementd m;
    m.velocity = eq14.trim().velocity + sigma;
    m.body_rate = eq14.trim().body_rate + omega;
    return m;
  }
};

}  // namespace

int main() {
  // ---- configuration, once (plain numbers) --------------------------------------------------
  const auto body = MassPropertiesd::create(636.6, InertiaComponentsd{9496, 55814, 63100, 0, -982, 0});
  const Trimd trim{V3(500, 20, 2), V3(0.1, 0.1, 0.1)};  // F-16, Sec. VII.C
  // γ = 2, ρu = 1 and ρσ = ρω = ρη = 0.4567: the paper's unit weights scaled by max_performance.
  const DesignWeightsd weights{2, 0.4566914176248757, 0.4566914176248757, 0.4566914176248757, 1};
  // C̄σ = 9.62514, C̄ω = 1.44603 in physical units (Eq. 58): the c_sigma, c_omega `nlhinf design`
  // prints for data/scenarios/f16_certified_400hz.toml.
  const ControlGainsd gains{307680.7087056499, 4583080.083264686, 0.0};  // slug/s, slug·ft²/s
  SaturationLimitsd limits;
  limits.force = V3(2.0e4, 2.0e4, 2.0e4);   // lbf
  limits.moment = V3(5.0e4, 5.0e4, 5.0e4);  // ft·lbf
  if (!body) return std::printf("mass properties refused: %s\n", describe(body.status())), 1;
  const auto mode = VelocityBodyRateModed::create(body.value(), trim, weights, gains);
  if (!mode) return std::printf("mode refused: %s\n", describe(mode.status())), 1;
  auto made = SampledVelocityBodyRateControllerd::create(mode.value(), limits);
  if (!made) return std::printf("controller refused: %s\n", describe(made.status())), 1;
  SampledVelocityBodyRateControllerd& controller = made.value();
  // The certificate in the problem the design solved (normalized, Sec. VII.B): λ̄max < 0.
  const auto scales = Normalizationd::create(body.value(), trim, 500.0);
  if (!scales) return std::printf("normalization refused: %s\n", describe(scales.status())), 1;
  const auto normalized = VelocityBodyRateModed::create(
      scales.value().normalize(body.value()), scales.value().normalize(trim), weights, scales.value().normalize(gains));
  if (!normalized) return std::printf("normalized mode refused: %s\n", describe(normalized.status())), 1;
  const double lambda_bar = normalized.value().certificate().lambda_max;

  // ---- the fixed-rate loop --------------------------------------------------------------------
  constexpr double rate = 400;  // Hz: above the 328.6 Hz the certificate needs with 2 ms of margin
  constexpr double dt = 1 / rate;
  constexpr long samples = 12000;  // 30 s
  SimulatedVehicle plant{PerturbationDynamics<double>(body.value(), trim), V3(30, -10, 5), V3(0.05, -0.05, 0.02)};
  const double start = std::hypot(plant.sigma.norm(), plant.omega.norm());
  long saturated = 0, rejected = 0;
  bool within_limits = true;
  for (long k = 0; k < samples; ++k) {
    Measurementd m = plant.measure();
    if (k == 600) m.body_rate(1) = std::nan("");  // a sensor glitch at t = 1.5 s
    const Commandd u = controller.update(m);      // the flight-software call
    if (u.status.any_saturated()) ++saturated;
    if (u.status.rejected()) ++rejected;
    within_limits = within_limits && (u.force.cwiseAbs().array() <= limits.force.array()).all() &&
                    (u.moment.cwiseAbs().array() <= limits.moment.array()).all() && u.stacked().allFinite();
    if (k % 2000 == 0)
      std::printf("t = %5.2f s  |sigma| = %10.4g ft/s  |omega| = %10.4g rad/s  status = 0x%02x\n", k * dt,
                  plant.sigma.norm(), plant.omega.norm(), static_cast<unsigned>(u.status.bits));
    plant.advance(u, dt, 4);  // the vehicle flies 2.5 ms with the held command
  }
  const double end = std::hypot(plant.sigma.norm(), plant.omega.norm());
  std::printf("after %ld samples at %g Hz: |[sigma; omega]| %.4g -> %.4g, %ld saturated, %ld rejected\n", samples, rate,
              start, end, saturated, rejected);

  int failures = 0;
  const auto expect = [&](bool ok, const char* what) {
    std::printf("%-60s %s\n", what, ok ? "ok" : "WRONG");
    failures += ok ? 0 : 1;
  };
  expect(end < 1e-3 * start, "the sampled loop converged (error down by 1000x)");
  expect(within_limits, "every command finite and within its limits");
  expect(saturated > 0, "the initial error saturated some axis");
  expect(rejected == 1, "the NaN measurement was rejected, once");
  std::printf("lambda_max_bar = %.6g (M of Eq. 28, normalized problem)\n", lambda_bar);
  expect(lambda_bar < 0, "the design is certified (lambda_max_bar < 0)");
  return failures == 0 ? 0 : 1;
}
