#pragma once
// Closed loops of the paper's two vehicles for the simulation tests: the F-16 of Sec. VII.C
// (modes 1 and 2) and the Lynx of Fig. 7 (hover), with gains 1.1 × the analytic bounds in
// normalized units (as data/scenarios/*.toml) or the paper's printed gains, and the gust models.

#include <cmath>
#include <vector>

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
  Design d;
  d.body = f16();
  d.trim = f16_trim();
  if (attitude) d.trim.body_rate.setZero();
  d.normalization = Normalizationd::create(d.body, 500.0).value;
  d.weights = paper_weights();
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
  Design d;
  d.body = lynx();
  d.normalization = Normalizationd::create(d.body, 715.0).value;
  d.weights = paper_weights();
  const MassPropertiesd nb = d.body_bar();
  d.barred.c_sigma = 1.1 * HoverVelocityLoopd::c_sigma_bound(nb, d.weights);
  d.barred.c_omega_eps = 1.1 * HoverAttitudeLoopd::c_omega_eps_bound(d.weights);
  d.barred.c_omega = 1.1 * HoverAttitudeLoopd::c_omega_bound(nb, d.weights, d.barred.c_omega_eps);
  d.physical = d.normalization.to_physical(d.barred);
  return d;
}

using Mode1Law = sim::VelocityBodyRateLaw<double>;
using Mode2Law = sim::VelocityAttitudeLaw<double>;
using HoverLaw = sim::HoverLaw<double>;
using HoverVelocityLaw = sim::HoverVelocityOnlyLaw<double>;

inline Mode1Law mode1_law(const Design& d, bool normalized) {
  return Mode1Law(normalized ? VelocityBodyRateModed::create(d.body_bar(), d.trim_bar(), d.weights, d.barred).value
                             : VelocityBodyRateModed::create(d.body, d.trim, d.weights, d.physical).value);
}
inline Mode2Law mode2_law(const Design& d, bool normalized) {
  return Mode2Law(normalized ? VelocityAttitudeModed::create(d.body_bar(), d.trim_bar(), d.weights, d.barred).value
                             : VelocityAttitudeModed::create(d.body, d.trim, d.weights, d.physical).value);
}
inline HoverLaw hover_law(const Design& d, bool normalized) {
  return HoverLaw(normalized ? HoverModed::create(d.body_bar(), d.weights, d.barred).value
                             : HoverModed::create(d.body, d.weights, d.physical).value);
}
inline HoverVelocityLaw hover_velocity_law(const Design& d, bool normalized) {
  return HoverVelocityLaw(normalized ? HoverVelocityLoopd::create(d.body_bar(), d.weights, d.barred).value
                                     : HoverVelocityLoopd::create(d.body, d.weights, d.physical).value);
}

/// The closed loop of a law maker (mode1_law, ...) and a gust model.
template <class Law, class Gust>
sim::ClosedLoop<Law, Gust> make_loop(const Design& d, Law (*law)(const Design&, bool), const Gust& gust) {
  return sim::ClosedLoop<Law, Gust>(d.body, d.trim, law(d, false), law(d, true), d.normalization, gust);
}

/// Dryden at V_t = |Σ0|, b = 30 ft (data/vehicles/f16.toml), σ_w of Eq. (55).
inline sim::DrydenGust<double> f16_dryden(const Design& d, double scale_length, double sample_time = 0.01) {
  const double sigma_w = thunderstorm_intensity(scale_length, UnitSystem::imperial);
  return sim::DrydenGust<double>(
      DrydenFilterd::create({d.trim.velocity.norm(), scale_length, sigma_w, 30.0}, sample_time).value);
}

/// Gauss–Markov force and moment disturbances for hover: rms force 200 lbf, moment 500 ft·lbf, τ = 1 s.
inline sim::GaussMarkovGust<double> hover_gauss_markov(double sample_time = 0.01) {
  GaussMarkovParametersd p;
  p.intensity << 200, 200, 200, 500, 500, 500;
  p.correlation_time.setConstant(1.0);
  return sim::GaussMarkovGust<double>(GaussMarkovFilterd::create(p, sample_time).value);
}

/// A trajectory sampled at the output times.
template <class Loop>
struct Trajectory {
  std::vector<double> t;
  std::vector<typename Loop::State> x;
  sim::SimulationReport report;
};

/// Runs `loop` from x0 with gust noise from (seed, run 0) when the gust has noise. Without
/// exponential_rk4 unless asked (`simulate_exponential`): its code is costly to compile.
template <class Loop, bool with_exponential = false>
Trajectory<Loop> simulate(const Loop& loop, const typename Loop::State& x0, const sim::SimulationOptions& o,
                          std::uint64_t seed = 1) {
  Trajectory<Loop> tr;
  typename Loop::State x = x0;
  const auto sink = [&](double t, const typename Loop::State& y) {
    tr.t.push_back(t);
    tr.x.push_back(y);
  };
  if constexpr (Loop::GustType::state_size > 0) {  // GustType: ClosedLoop's and SampledLoop's alike
    HeldNoiseSource<typename Loop::GustType::Filter> source(seed, 0, loop.gust().filter());
    tr.report = sim::simulate<with_exponential>(
        loop, x, o, [&] { return source.next(); }, sink);
  } else {
    tr.report = sim::simulate<with_exponential>(
        loop, x, o, [] { return typename Loop::Noise(); }, sink);
  }
  return tr;
}

/// simulate() with the exponential_rk4 path compiled in.
template <class Loop>
Trajectory<Loop> simulate_exponential(const Loop& loop, const typename Loop::State& x0, const sim::SimulationOptions& o,
                                      std::uint64_t seed = 1) {
  return simulate<Loop, true>(loop, x0, o, seed);
}

/// max over the samples of |a_i − b_i| over the components [from, from + count), divided by the
/// max of |b_i| there: the error of a block of the state relative to its own scale.
template <class Loop>
double block_error(const Trajectory<Loop>& a, const Trajectory<Loop>& b, int from, int count) {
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

}  // namespace nlhinf::test
