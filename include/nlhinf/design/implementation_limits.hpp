#pragma once
/// @file
/// What the hardware a design flies on asks of it, and whether a design's loop meets that: every
/// loop-at-a-time delay margin at least a minimum, every crossover at most a maximum, and, for a
/// controller sampled at f_s behind a zero-order hold, the hold's loop stable with its half-sample
/// lag counted against the delay margin (docs/gain-design.md#designs-under-implementation-limits).
///
/// The loop is the one `nlhinf margins` analyses: the mode linearized at the trim with its plant
/// (analysis/loop_linearization.hpp), in physical units. Part of nlhinf::design: it allocates
/// (the sampled loop's size grows with the plant's delay) and is not real-time.

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>

#include "nlhinf/analysis/loop_linearization.hpp"
#include "nlhinf/analysis/margins.hpp"
#include "nlhinf/control/modes.hpp"
#include "nlhinf/core/gains.hpp"
#include "nlhinf/core/matrix_exponential.hpp"
#include "nlhinf/core/plant.hpp"
#include "nlhinf/core/weights.hpp"
#include "nlhinf/design/channel_crossovers.hpp"

namespace nlhinf {

/// Limits a design must meet; the defaults ask nothing.
struct ImplementationLimits {
  double min_delay_margin_s = 0;                                         ///< every loop-at-a-time delay margin ≥ this
  double max_crossover_rad_s = std::numeric_limits<double>::infinity();  ///< every channel's crossover ≤ this
  double sample_rate_hz = 0;  ///< f_s of the zero-order hold; 0 = the continuous law

  /// Whether any limit is set.
  [[nodiscard]] bool any() const noexcept {
    return min_delay_margin_s > 0 || std::isfinite(max_crossover_rad_s) || sample_rate_hz > 0;
  }
  /// The delay margin the loop needs: the minimum plus, when sampled, the hold's half-sample lag.
  [[nodiscard]] double required_delay_margin_s() const noexcept {
    return min_delay_margin_s + (sample_rate_hz > 0 ? 0.5 / sample_rate_hz : 0.0);
  }
};

/// Gains scaled gain by gain: a problem's gains times the factors that take them to physical ones
/// (Normalization::gain_sigma(), gain_omega(), gain_omega_eps() for the normalized problem).
[[nodiscard]] inline ControlGains<double> physical_gains(const ControlGains<double>& g,
                                                         const ControlGains<double>& to_physical) noexcept {
  return {g.c_sigma * to_physical.c_sigma, g.c_omega * to_physical.c_omega, g.c_omega_eps * to_physical.c_omega_eps};
}

/// A physical loop to evaluate gains on: the mode, the vehicle and trim it was designed for, its
/// weights, and the plant it flies (the true vehicle, actuators, delay).
struct LoopModel {
  ModeId mode = ModeId::of<VelocityBodyRateMode>();
  MassPropertiesd body;  ///< the model the law is built from (physical units)
  Trim<double> trim;
  DesignWeightsd weights;
  Plantd plant;
};

/// The linear loop of `gains` (physical units) on the model; an invalid loop (LinearLoop::valid()
/// false) when the mode refuses the gains.
[[nodiscard]] inline analysis::LinearLoop<double> linear_loop(const LoopModel& model,
                                                              const ControlGains<double>& gains) noexcept {
  return visit_mode(model.mode, [&](auto tag) {
    using M = typename decltype(tag)::template type<double>;
    const auto mode = M::create(model.body, model.trim, model.weights, gains);
    if (!mode.ok()) return analysis::LinearLoop<double>{};
    return analysis::linearize_loop(mode.value(), model.plant);
  });
}

/// The longest plant delay, in whole samples, zero_order_hold_spectral_radius evaluates (each
/// sample of delay adds six states to the sampled loop).
inline constexpr int max_hold_delay_samples = 48;

/// The spectral radius of the loop sampled every `period` seconds behind a zero-order hold: the
/// command u_k = K x(kT) held over [kT + τ, (k+1)T + τ) (τ the loop's delay, as sim::SampledLoop
/// applies it). With τ = dT + δ, 0 ≤ δ < T, the input over [kT, (k+1)T) is u_{k−d−1} until kT + δ and
/// u_{k−d} after it, so x_{k+1} = Φ x_k + Φ(T−δ) Γ(δ) u_{k−d−1} + Γ(T−δ) u_{k−d} exactly (Φ(t), Γ(t)
/// the held-input discretization over t, core/matrix_exponential.hpp), and the state
/// [x_k; u_{k−1}; …; u_{k−d−1}] evolves linearly. < 1: stable. NaN for an invalid loop or period,
/// or a delay of more than max_hold_delay_samples samples.
[[nodiscard]] inline double zero_order_hold_spectral_radius(const analysis::LinearLoop<double>& loop, double period) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!loop.valid() || !(period > 0) || !std::isfinite(period)) return nan;
  const int n = loop.states();
  const int inputs = analysis::loop_channels;
  const double tau = loop.delay;
  const int d = static_cast<int>(std::floor(tau / period));
  const double delta = tau - d * period;       // in [0, T)
  if (d > max_hold_delay_samples) return nan;  // not evaluated: the state would grow past ~300
  const int size = n + inputs * (d + 1);
  const Eigen::MatrixXd a = loop.a.topLeftCorner(n, n);
  const Eigen::MatrixXd b = loop.b.topRows(n);
  const Eigen::MatrixXd k = loop.k.leftCols(n);
  const auto late = discretize_held_input(a, b, period - delta);  // over [kT + δ, (k+1)T): u_{k−d}
  const auto early = discretize_held_input(a, b, delta);          // over [kT, kT + δ): u_{k−d−1}
  Eigen::MatrixXd z = Eigen::MatrixXd::Zero(size, size);
  z.topLeftCorner(n, n) = late.phi * early.phi;
  const Eigen::MatrixXd newer = late.gamma, older = late.phi * early.gamma;
  // Blocks after x: u_{k−1}, …, u_{k−d−1} at offsets n + 6(j − 1).
  const auto block = [&](int j) { return n + inputs * (j - 1); };
  if (d == 0)
    z.topLeftCorner(n, n) += newer * k;  // u_{k−d} = u_k = K x_k
  else
    z.block(0, block(d), n, inputs) += newer;
  z.block(0, block(d + 1), n, inputs) += older;
  z.block(block(1), 0, inputs, n) = k;  // the next u_{k} = K x_k
  for (int j = 2; j <= d + 1; ++j) z.block(block(j), block(j - 1), inputs, inputs).setIdentity();
  if (!z.allFinite()) return nan;
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(z, false);
  if (solver.info() != Eigen::Success) return nan;
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

/// The timing of a loop: its smallest loop-at-a-time delay margin, its largest crossover (as
/// `nlhinf margins` prints them, to its grid's refinement), and its stability, continuous and (when
/// sampled) behind the hold.
struct LoopTiming {
  double delay_margin_s = std::numeric_limits<double>::infinity();  ///< min over the six channels
  int delay_channel = -1;                                           ///< the channel setting it (−1: none)
  double crossover_rad_s = 0;                                       ///< max over the channels (0: none)
  int crossover_channel = -1;                                       ///< the channel setting it (−1: none)
  bool stable = false;                                              ///< the continuous loop (with its delay) is stable
  double hold_spectral_radius = std::numeric_limits<double>::quiet_NaN();  ///< sampled only
};

/// The plant-input channels a timing looks at: all six, or one group of them.
enum class ChannelGroup { all, forces, moments };

/// The timing of `loop` over the channels of `group`; the hold's spectral radius when
/// `sample_rate_hz` > 0. Stable: A + BK Hurwitz and, with a delay, the delay below the
/// all-channel delay margin (analysis::closed_loop_stability). A delay-free loop's crossovers are
/// exact (design/channel_crossovers.hpp; `options` unused); a delayed loop's come from
/// analysis::channel_margins on the grid of `options` (the loop-at-a-time loop is not rational).
[[nodiscard]] inline LoopTiming loop_timing(const analysis::LinearLoop<double>& loop, double sample_rate_hz = 0,
                                            ChannelGroup group = ChannelGroup::all,
                                            const analysis::MarginOptions<double>& options = {}) {
  LoopTiming t;
  if (!loop.valid()) return t;
  const ExactLoop exact(loop);  // delay-free: the crossovers exactly, stability from A + BK
  t.stable = exact.valid() ? exact.spectral_abscissa() < 0 : analysis::closed_loop_stable(loop, options);
  const int first = group == ChannelGroup::moments ? 3 : 0;
  const int last = group == ChannelGroup::forces ? 3 : analysis::loop_channels;
  for (int c = first; c < last; ++c) {
    double delay_margin = 0, crossover = 0;
    if (const ChannelCrossovers crossovers = exact.channel(c); crossovers.evaluated) {
      delay_margin = crossovers.delay_margin_s;
      crossover = crossovers.crossover_rad_s;
    } else {  // a delayed loop (not rational) or a failed eigenvalue solve: the frequency grid
      const analysis::LoopMargins<double> m = analysis::channel_margins(loop, c, options);
      delay_margin = m.delay_margin_s;
      crossover = m.crossover_rad_s;
    }
    if (!std::isnan(t.delay_margin_s) && !(delay_margin >= t.delay_margin_s)) {  // smaller, or NaN (then kept)
      t.delay_margin_s = delay_margin;
      t.delay_channel = c;
    }
    if (crossover > t.crossover_rad_s) {
      t.crossover_rad_s = crossover;
      t.crossover_channel = c;
    }
  }
  if (sample_rate_hz > 0) t.hold_spectral_radius = zero_order_hold_spectral_radius(loop, 1.0 / sample_rate_hz);
  return t;
}

/// Which limits a loop meets.
struct LimitVerdict {
  bool stable = false;     ///< the continuous loop is stable
  bool delay = false;      ///< delay margin ≥ required_delay_margin_s()
  bool crossover = false;  ///< crossover ≤ max_crossover_rad_s
  bool hold = false;       ///< sampled: the hold's loop stable (spectral radius < 1); continuous: true
  [[nodiscard]] bool met() const noexcept { return stable && delay && crossover && hold; }
};

/// The verdict of `limits` on a loop's timing.
[[nodiscard]] inline LimitVerdict judge(const LoopTiming& t, const ImplementationLimits& limits) noexcept {
  LimitVerdict v;
  v.stable = t.stable;
  v.delay = t.delay_margin_s >= limits.required_delay_margin_s();
  v.crossover = t.crossover_rad_s <= limits.max_crossover_rad_s;
  v.hold = !(limits.sample_rate_hz > 0) || t.hold_spectral_radius < 1;
  return v;
}

}  // namespace nlhinf
