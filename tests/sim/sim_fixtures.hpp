#pragma once
// Closed loops of the paper's two vehicles for the simulation tests: the F-16 of Sec. VII.C
// (modes 1 and 2) and the Lynx of Fig. 7 (hover), with gains 1.1 × the analytic bounds in
// normalized units (as data/scenarios/*.toml) or the paper's printed gains, and the gust models;
// and the integration helpers: one per stepper (sim::integrate with that stepper only, so a test
// instantiates just the integrators it uses: the exponential one is costly to compile), and
// simulate() for the runtime dispatch of sim::simulate.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "nlhinf/control/modes.hpp"
#include "nlhinf/gust/held_noise.hpp"
#include "nlhinf/sim/closed_loop.hpp"
#include "nlhinf/sim/gust_models.hpp"
#include "nlhinf/sim/simulate.hpp"
#include "support/test_support.hpp"

namespace nlhinf::test {

/// A vehicle, trim, normalization, weights and gains (barred and physical, Eq. 58).
struct Design {
  MassPropertiesd body;
  Trim<double> trim;
  Normalizationd normalization;
  DesignWeightsd weights;
  ControlGains<double> barred;
  ControlGains<double> physical;

  [[nodiscard]] MassPropertiesd body_bar() const { return normalization.normalize(body); }
  [[nodiscard]] Trim<double> trim_bar() const { return normalization.normalize(trim); }
};

enum class Gains { bounds, paper };

/// F-16, mode 1 (Ω0 = [0.1, 0.1, 0.1]) or, with `attitude`, mode 2 (Ω0 = 0); U0 = 500 ft/s.
/// Bounds: C̄σ = 1.1 × Eq. (30a) or (43b), C̄ωε = 1.1 × Eq. (43a), C̄ω = 1.1 × Eq. (30b) or (43c).
inline Design f16_design(Gains gains = Gains::bounds, bool attitude = false) {
  Design d{f16(), f16_trim(), Normalizationd::create(f16(), 500.0).value(), paper_weights(), {}, {}};
  if (attitude) d.trim.body_rate.setZero();
  const MassPropertiesd nb = d.body_bar();
  const Trim<double> nt = d.trim_bar();
  if (gains == Gains::paper) {
    d.barred = {0.0356, 0.0281, 0.0};  // Sec. VII.D.1, as printed
  } else if (attitude) {
    d.barred.c_sigma = 1.1 * VelocityAttitudeModed::c_sigma_bound(nb, d.weights);
    d.barred.c_omega_eps = 1.1 * VelocityAttitudeModed::c_omega_eps_bound(d.weights);
    d.barred.c_omega =
        1.1 * VelocityAttitudeModed::c_omega_bound(nb, nt, d.weights, d.barred.c_sigma, d.barred.c_omega_eps);
  } else {
    d.barred.c_sigma = 1.1 * VelocityBodyRateModed::c_sigma_bound(nb, d.weights);
    d.barred.c_omega = 1.1 * VelocityBodyRateModed::c_omega_bound(nb, nt, d.weights, d.barred.c_sigma);
  }
  d.physical = d.normalization.to_physical(d.barred);
  return d;
}

/// Lynx in hover (Σ0 = Ω0 = 0), reference speed 715 ft/s (the assumed tip speed of
/// data/scenarios/lynx_hover.toml); gains 1.1 × Eqs. (53), (43a), (49) corrected.
inline Design lynx_design() {
  Design d{lynx(), Trim<double>{}, Normalizationd::create(lynx(), 715.0).value(), paper_weights(), {}, {}};
  const MassPropertiesd nb = d.body_bar();
  d.barred.c_sigma = 1.1 * HoverVelocityLoopd::c_sigma_bound(nb, d.weights);
  d.barred.c_omega_eps = 1.1 * HoverAttitudeLoopd::c_omega_eps_bound(d.weights);
  d.barred.c_omega = 1.1 * HoverAttitudeLoopd::c_omega_bound(nb, d.weights, d.barred.c_omega_eps);
  d.physical = d.normalization.to_physical(d.barred);
  return d;
}

using Mode1 = VelocityBodyRateModed;
using Mode2 = VelocityAttitudeModed;
using Hover = HoverModed;
using HoverVelocity = HoverVelocityOnlyModed;
using OpenLoop = OpenLoopModed;

/// The mode of a design, physical units, or normalized (the barred gains of the normalized vehicle).
template <class Mode>
Mode make_mode(const Design& d, bool normalized = false) {
  return normalized ? Mode::create(d.body_bar(), d.trim_bar(), d.weights, d.barred).value()
                    : Mode::create(d.body, d.trim, d.weights, d.physical).value();
}

/// The closed loop of a registered mode and a gust model.
template <class Mode, class Gust>
sim::ClosedLoop<Mode, Gust> make_loop(const Design& d, const Gust& gust) {
  return sim::ClosedLoop<Mode, Gust>(make_mode<Mode>(d), d.normalization, gust);
}

/// x(0) from σ(0), ω(0), q(0) (gust filters, integrals and a sampled loop's hold at zero).
template <class Loop>
typename Loop::State initial(const Loop& loop, const Vector3<double>& sigma, const Vector3<double>& omega,
                             const Quaternion<double>& q = identity_quaternion<double>()) {
  return loop.initial_state(Deviationd{sigma, omega, q});
}

/// Dryden at V_t = |Σ0|, b = 30 ft (data/vehicles/f16.toml), σ_w of Eq. (55).
inline sim::DrydenGust<double> f16_dryden(const Design& d, double scale_length, double sample_time = 0.01) {
  const double sigma_w = thunderstorm_intensity(scale_length, UnitSystem::imperial);
  return sim::DrydenGust<double>(
      DrydenFilterd::create({d.trim.velocity.norm(), scale_length, sigma_w, 30.0}, sample_time).value());
}

/// Gauss–Markov force and moment disturbances for hover: rms force 200 lbf, moment 500 ft·lbf, τ = 1 s.
inline sim::GaussMarkovGust<double> hover_gauss_markov(double sample_time = 0.01) {
  GaussMarkovParametersd p;
  p.intensity << 200, 200, 200, 500, 500, 500;
  p.correlation_time.setConstant(1.0);
  return sim::GaussMarkovGust<double>(GaussMarkovFilterd::create(p, sample_time).value());
}

/// A trajectory sampled at t = 0 and the output times.
template <class Loop>
struct Trajectory {
  std::vector<double> t;
  std::vector<typename Loop::State> x;
  sim::SimulationReport report;
};

/// Integrates `loop` from x0 over the schedule of `o` with `stepper`, the gust noise of (seed, run 0).
template <class Loop, class Stepper>
Trajectory<Loop> integrate_with(const Loop& loop, const typename Loop::State& x0, const sim::SimulationOptions& o,
                                Stepper& stepper, std::uint64_t seed) {
  REQUIRE(sim::validate(o) == sim::OptionsProblem::none);
  Trajectory<Loop> tr;
  typename Loop::State x = x0;
  auto source = loop.gust().noise_source(seed);
  tr.report = sim::integrate(
      loop, x, sim::schedule_of(loop, o), stepper, [&] { return source.next(); },
      [&](double t, const typename Loop::State& y) {
        tr.t.push_back(t);
        tr.x.push_back(y);
      });
  return tr;
}

/// CVODE, o.method adams or bdf.
template <class Loop>
Trajectory<Loop> cvode(const Loop& loop, const typename Loop::State& x0, const sim::SimulationOptions& o,
                       std::uint64_t seed = 1) {
  REQUIRE((o.method == sim::Method::adams || o.method == sim::Method::bdf));
  sim::CvodeStepper<Loop> stepper(loop, o.cvode,
                                  o.method == sim::Method::bdf ? sim::CvodeMethod::bdf : sim::CvodeMethod::adams);
  REQUIRE(stepper.setup().ok());
  return integrate_with(loop, x0, o, stepper, seed);
}

/// rk4_hold, o.substeps per segment.
template <class Loop>
Trajectory<Loop> rk4(const Loop& loop, const typename Loop::State& x0, const sim::SimulationOptions& o,
                     std::uint64_t seed = 1) {
  sim::FixedStepper<Loop, sim::Rk4Step<Loop>> stepper(loop, sim::Rk4Step<Loop>(loop), o.substeps, o.cvode.max_steps);
  return integrate_with(loop, x0, o, stepper, seed);
}

/// exponential_rk4 or (o.method) exponential_rk4_gust, o.substeps per segment, the step of the
/// first hold (as sim::simulate makes it).
template <class Loop>
Trajectory<Loop> exponential(const Loop& loop, const typename Loop::State& x0, const sim::SimulationOptions& o,
                             std::uint64_t seed = 1) {
  REQUIRE(sim::is_exponential(o.method));
  const double hold = o.hold > 0 ? o.hold : o.output_step;
  const auto step =
      sim::ExponentialStep<Loop>::create(loop, hold / o.substeps, o.method == sim::Method::exponential_rk4_gust);
  REQUIRE(step.ok());
  sim::FixedStepper<Loop, sim::ExponentialStep<Loop>> stepper(loop, step.value(), o.substeps, o.cvode.max_steps);
  return integrate_with(loop, x0, o, stepper, seed);
}

/// sim::simulate: the stepper of o.method chosen at run time (every stepper is instantiated).
template <class Loop>
Trajectory<Loop> simulate(const Loop& loop, const typename Loop::State& x0, const sim::SimulationOptions& o,
                          std::uint64_t seed = 1) {
  Trajectory<Loop> tr;
  typename Loop::State x = x0;
  auto source = loop.gust().noise_source(seed);
  tr.report = sim::simulate(
      loop, x, o, [&] { return source.next(); },
      [&](double t, const typename Loop::State& y) {
        tr.t.push_back(t);
        tr.x.push_back(y);
      });
  return tr;
}

/// max over the samples of |a_i − b_i| over the components [from, from + count), divided by the
/// max of |b_i| there: the error of a block of the state relative to its own scale.
template <class A, class B>
double block_error(const Trajectory<A>& a, const Trajectory<B>& b, int from, int count) {
  double error = 0, scale = 0;
  for (std::size_t i = 0; i < a.x.size() && i < b.x.size(); ++i) {
    error = std::max(error, (a.x[i].segment(from, count) - b.x[i].segment(from, count)).cwiseAbs().maxCoeff());
    scale = std::max(scale, b.x[i].segment(from, count).cwiseAbs().maxCoeff());
  }
  return error / scale;
}

/// SimulationOptions for CVODE.
inline sim::SimulationOptions cvode_options(sim::Method m, double duration, double output_step, double hold,
                                            double rtol, double atol) {
  sim::SimulationOptions o;
  o.method = m;
  o.duration = duration;
  o.output_step = output_step;
  o.hold = hold;
  o.cvode.rtol = rtol;
  o.cvode.atol = atol;
  return o;
}

/// SimulationOptions for rk4_hold.
inline sim::SimulationOptions rk4_options(int substeps, double duration, double output_step, double hold) {
  sim::SimulationOptions o;
  o.method = sim::Method::rk4_hold;
  o.substeps = substeps;
  o.duration = duration;
  o.output_step = output_step;
  o.hold = hold;
  return o;
}

/// SimulationOptions for exponential_rk4 (or, with `gust`, exponential_rk4_gust).
inline sim::SimulationOptions etd_options(int substeps, double duration, double output_step, double hold,
                                          bool gust = false) {
  sim::SimulationOptions o = rk4_options(substeps, duration, output_step, hold);
  o.method = gust ? sim::Method::exponential_rk4_gust : sim::Method::exponential_rk4;
  return o;
}

}  // namespace nlhinf::test
