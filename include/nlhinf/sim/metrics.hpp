#pragma once
/// @file
/// The metrics of one simulated run, computed exactly as `nlhinf run` and `nlhinf sweep` print
/// them (docs/simulation.md, "Outputs and metrics"): rms h1, the L2 gain of ERRATA 14 and the
/// dissipation inequality it comes from, peaks over the output times, the final state. Real-time grade (no heap), so an
/// embedding user computes them as the tool does.

#include <algorithm>
#include <cmath>
#include <limits>

#include "nlhinf/core/attitude.hpp"
#include "nlhinf/core/constants.hpp"

namespace nlhinf::sim {

/// The metrics of one integration (a closed loop, or its open-loop twin).
struct Metrics {
  double rms_h1 = 0;      ///< sqrt(∫h1² dt / T), physical
  double rms_h1_bar = 0;  ///< sqrt(∫h̄1² dt̄ / T̄), normalized
  double l2_gain = 0;  ///< sqrt(∫z̄ᵀz̄ dt̄ / ∫d̄ᵀd̄ dt̄), normalized (ERRATA 14); NaN when ∫d̄ᵀd̄ = 0
  double z_energy = 0;              ///< ∫z̄ᵀz̄ dt̄, z̄ = [h̄1; ρu ū]
  double d_energy = 0;              ///< ∫d̄ᵀd̄ dt̄
  double peak_h1 = 0;               ///< max of h1 over the output times (t = 0 included), physical
  double peak_h1_bar = 0;           ///< the same, normalized
  double final_sigma = 0;           ///< ‖σ(T)‖
  double final_omega = 0;           ///< ‖ω(T)‖ (rad/s)
  double final_attitude_deg = 0;    ///< D(T) = 2 arccos|η| (Eq. 36) in degrees
  double final_lyapunov = 0;        ///< E(x(T)), physical (NaN without a Lyapunov function)
  double max_quaternion_drift = 0;  ///< max over the output times of |‖q‖ − 1|
  double peak_force = 0;            ///< max over the output times of ‖u_σ‖, the force demanded (physical)
  double peak_moment = 0;           ///< max over the output times of ‖u_ω‖, the moment demanded (physical)
  /// Ē(x̄(0)): the normalized problem's storage (Lyapunov) function at the start; NaN without one.
  double initial_storage = std::numeric_limits<double>::quiet_NaN();
  /// What the certificate guarantees from any x(0) is the dissipation inequality
  ///   ∫z̄ᵀz̄ dt̄ ≤ γ² ∫d̄ᵀd̄ dt̄ + 2 Ē(x̄(0))          (the HJPDI integrated: Ė ≤ ½γ²|d̄|² − ½|z̄|²),
  /// of which the L2-gain bound is the case x(0) = 0. This is its relative slack,
  /// 1 − ∫z̄ᵀz̄ / (γ²∫d̄ᵀd̄ + 2Ē(x̄(0))): ≥ 0 when the run satisfies it. NaN without a storage
  /// function or when the right-hand side is 0 (no disturbance, x(0) = 0).
  double dissipation_margin = std::numeric_limits<double>::quiet_NaN();
};

/// Accumulates a run's metrics: observe() at every output time (the sink of sim::simulate), then
/// finish() with the final state.
template <class Loop>
class MetricsRecorder {
 public:
  using State = typename Loop::State;

  explicit MetricsRecorder(const Loop& loop) noexcept : loop_(&loop) {}
  /// The same for a run from x0, whose storage Ē(x̄(0)) the dissipation inequality needs.
  MetricsRecorder(const Loop& loop, const State& x0) noexcept
      : loop_(&loop), initial_storage_(double(loop.sample(x0).lyapunov_bar)) {}

  /// The state at an output time.
  void observe(const State& x) noexcept {
    const auto p = loop_->performance(x);
    const auto u = loop_->control(x);
    observe(double(p.h1), double(p.h1_bar), double(Loop::attitude(x).norm()), double(u.template head<3>().norm()),
            double(u.template tail<3>().norm()));
  }
  /// The same from values already computed (a CSV row's sample): h1, h̄1, ‖q‖, ‖u_σ‖, ‖u_ω‖.
  void observe(double h1, double h1_bar, double attitude_norm, double force, double moment) noexcept {
    m_.peak_h1 = std::max(m_.peak_h1, h1);
    m_.peak_h1_bar = std::max(m_.peak_h1_bar, h1_bar);
    m_.max_quaternion_drift = std::max(m_.max_quaternion_drift, std::abs(attitude_norm - 1));
    m_.peak_force = std::max(m_.peak_force, force);
    m_.peak_moment = std::max(m_.peak_moment, moment);
  }

  /// The metrics of the run that ended at x(T), T = `duration`.
  [[nodiscard]] Metrics finish(const State& x, double duration) const noexcept {
    Metrics m = m_;
    const auto end = loop_->sample(x);
    const double duration_bar = duration / double(loop_->normalization().time());
    m.rms_h1 = std::sqrt(std::max(0.0, double(end.integrals(0))) / duration);
    m.rms_h1_bar = std::sqrt(std::max(0.0, double(end.integrals(1))) / duration_bar);
    m.z_energy = double(end.integrals(2));
    m.d_energy = double(end.integrals(3));
    m.l2_gain =
        m.d_energy > 0 ? std::sqrt(std::max(0.0, m.z_energy) / m.d_energy) : std::numeric_limits<double>::quiet_NaN();
    m.final_sigma = double(end.sigma.norm());
    m.final_omega = double(end.omega.norm());
    m.final_attitude_deg = double(geodesic_distance(end.attitude)) * Constants<double>::degrees_per_radian();
    m.final_lyapunov = double(end.lyapunov);
    m.initial_storage = initial_storage_;
    const double gamma = double(loop_->mode().weights().gamma);
    const double supply = gamma * gamma * m.d_energy + 2 * initial_storage_;
    if (supply > 0) m.dissipation_margin = 1 - m.z_energy / supply;  // NaN propagates from the storage
    return m;
  }

 private:
  const Loop* loop_;
  double initial_storage_ = std::numeric_limits<double>::quiet_NaN();
  Metrics m_;
};

}  // namespace nlhinf::sim
