#pragma once
/// @file
/// The price of the certificate: the least rate gain any certified design may have, and what it
/// costs in delay margin, crossover and sample rate (docs/gain-design.md#the-price-of-the-certificate).
///
/// In modes 1 and 2 the cross term of the certificate through S(Σ0) (the trim velocity turning a
/// rate error into a velocity error, Eqs. 28 and 42) puts a floor under the rate gain, whatever the
/// performance weights and the other gains: Cω > C* (each mode's rate_gain_infimum). With the law's
/// rate feedback u_ω = −Cω ω/ρu² (Eqs. 31b, 45) that is a floor under the rate loops' bandwidth.
/// The certified designs at a given γ and ρu are, over all weights, exactly Cω > C* with every
/// other gain > 0; their delay margins are largest as Cω → C* and the other gains → 0, which
/// leaves the rate loops alone to set the margin (the velocity and attitude loops no longer cross
/// over where it matters). That limiting design is evaluated here, on the physical loop.

#include <cmath>
#include <limits>

#include "nlhinf/control/modes.hpp"
#include "nlhinf/design/implementation_limits.hpp"
#include "nlhinf/design/problem.hpp"

namespace nlhinf {

/// The infimum C* of the rate gain Cω over every design certified in `problem` (any gains, any
/// weights ρσ, ρω, ρη > 0; its γ and ρu), in the problem's units. 0 when there is no floor (hover,
/// or Σ0 = Ω0 = 0); NaN when the mode has no rate gain to design or γ ≤ ρu.
[[nodiscard]] inline double certified_rate_gain_infimum(const DesignProblem& problem) noexcept {
  return visit_mode(problem.mode, [&](auto tag) {
    using M = typename decltype(tag)::template type<double>;
    if constexpr (!ModeProperties<M>::has_certificate || !ModeProperties<M>::gains.c_omega) {
      return std::numeric_limits<double>::quiet_NaN();
    } else {
      return M::rate_gain_infimum(problem.body, problem.trim, problem.weights);
    }
  });
}

/// The relative size of the other gains in the limiting design (they tend to 0 in the supremum):
/// small enough that their loops cross over decades below the rate loops.
inline constexpr double limiting_gain_fraction = 1e-6;

/// What the certificate costs a design of `problem` flying the loop `model`.
struct CertifiedBandwidthLimit {
  double rate_gain = std::numeric_limits<double>::quiet_NaN();  ///< C*, the problem's units (NaN: no rate gain)
  ControlGains<double> limiting_gains;  ///< problem units: Cω = C*, the others limiting_gain_fraction × C*
  /// The supremum over certified designs of the smallest loop-at-a-time delay margin [s]; +∞ when
  /// there is no floor (every gain may tend to 0).
  double max_delay_margin_s = std::numeric_limits<double>::infinity();
  int delay_channel = -1;          ///< the channel setting it (−1: none)
  double min_crossover_rad_s = 0;  ///< the infimum of the largest crossover [rad/s]
  /// The least sample rate [Hz] at which a certified design meets the hold rule of
  /// ImplementationLimits (hold stable, delay margin ≥ min_delay_margin_s + T/2); 0 without a
  /// floor, +∞ when max_delay_margin_s ≤ min_delay_margin_s.
  double min_sample_rate_hz = 0;
};

/// The least f_s at which `loop` meets the hold rule with `min_delay_margin_s`, given its
/// continuous delay margin: max(1/(2(margin − minimum)), the least f_s whose hold is stable), the
/// latter by bisection in log f_s (to 1e-6 relative) from a bracket grown by doubling. +∞ when
/// margin ≤ minimum, or when no rate holds the loop up to 1e12 Hz or, with a plant delay τ, up to
/// max_hold_delay_samples / τ (where the sampled loop is no longer evaluated).
[[nodiscard]] inline double least_sample_rate(const analysis::LinearLoop<double>& loop, double delay_margin_s,
                                              double min_delay_margin_s) {
  const double inf = std::numeric_limits<double>::infinity();
  if (!(delay_margin_s > min_delay_margin_s)) return inf;
  const double half_sample = std::isfinite(delay_margin_s) ? 0.5 / (delay_margin_s - min_delay_margin_s) : 0.0;
  const double highest = loop.delay > 0 ? max_hold_delay_samples / loop.delay : 1e12;
  const auto holds = [&](double f) { return zero_order_hold_spectral_radius(loop, 1.0 / f) < 1; };
  double lo = half_sample > 0 ? half_sample : 1e-3;
  if (lo > highest) return inf;
  if (holds(lo)) {
    if (half_sample > 0) return half_sample;
    while (lo > 1e-12 && holds(lo / 2)) lo /= 2;  // no half-sample floor: find where the hold fails
    if (lo <= 1e-12) return 0;
    lo /= 2;
  }
  double hi = std::min(lo * 2, highest);
  while (!holds(hi)) {
    if (hi >= highest) return inf;
    lo = hi;
    hi = std::min(hi * 2, highest);
  }
  for (int i = 0; i < 100 && hi - lo > 1e-6 * hi; ++i) {
    const double mid = std::sqrt(lo * hi);
    (holds(mid) ? hi : lo) = mid;
  }
  return hi;
}

/// The price of the certificate of `problem` (normalized or physical units) on the physical loop
/// `model`; `to_physical` holds the factors taking the problem's gains to physical ones
/// (Normalization::gain_sigma() … for the normalized problem, 1 for a physical one).
/// `min_delay_margin_s` enters min_sample_rate_hz only.
[[nodiscard]] inline CertifiedBandwidthLimit certified_bandwidth_limit(const DesignProblem& problem,
                                                                       const ControlGains<double>& to_physical,
                                                                       const LoopModel& model,
                                                                       double min_delay_margin_s = 0) {
  CertifiedBandwidthLimit out;
  out.rate_gain = certified_rate_gain_infimum(problem);
  if (!(out.rate_gain > 0)) return out;  // no floor (0) or no rate gain (NaN): nothing limits the margins
  const GainSet used = gains_used_by(problem.mode);
  const double small = limiting_gain_fraction * out.rate_gain;
  out.limiting_gains = ControlGains<double>{used.c_sigma ? small : 0.0, out.rate_gain, used.c_omega_eps ? small : 0.0};
  const analysis::LinearLoop<double> loop = linear_loop(model, physical_gains(out.limiting_gains, to_physical));
  const LoopTiming timing = loop_timing(loop);
  out.max_delay_margin_s = timing.delay_margin_s;
  out.delay_channel = timing.delay_channel;
  out.min_crossover_rad_s = timing.crossover_rad_s;
  out.min_sample_rate_hz = least_sample_rate(loop, timing.delay_margin_s, min_delay_margin_s);
  return out;
}

}  // namespace nlhinf
