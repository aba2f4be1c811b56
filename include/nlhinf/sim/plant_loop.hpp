#pragma once
/// @file
/// A closed loop whose plant has actuators and a transport delay (core/plant.hpp): the command of
/// the law (sim/closed_loop.hpp) or of the sampled-data controller (sim/sampled_loop.hpp) reaches
/// the vehicle through the delay τ_d, then through each channel's actuator; Eq. (14) is driven by
/// what the actuators apply. The paper's certificate assumes neither (docs/robustness.md).
///
/// State: the inner loop's state x_i (its layout, size `inner_size`) followed by
///
///   index                        content
///   actuator_index + j           a_j, the force or moment channel j applies (first or second order)
///   actuator_rate_index + j      ȧ_j (second-order channels)
///   clock_index                  t (ṫ = 1): the delayed law reads the history at t − τ_d
///
/// (the entries of ideal channels, and the rates of first-order ones, stay zero). x(0) has every
/// actuator at rest at a = 0 — the trim force and moment applied — and t = 0.
///
/// The delay:
///   - continuous law: v(t) = u(x(t − τ_d)), the law evaluated on the recorded past of σ, ω, q
///     (sim/delay_history.hpp; the driver records every accepted step and keeps the steps at most
///     τ_d long). Before t = 0 the vehicle sat at x(0): v(t) = u(x(0)) for t < τ_d.
///   - sampled controller: the command of sample t_k is applied from t_k + τ_d on (the driver
///     queues it and the schedule restarts the integrator at each arrival); until the first
///     arrival the plant applies the command of the sample at t = 0 (the same convention).
///
/// The sensors (core/plant.hpp, Sensors): the law reads σ̃ = σ + b_Σ + n_Σ, ω̃ = ω + b_Ω + n_Ω
/// (Σ̃ − Σ0 = σ̃, as Ω̃ − Ω0 = ω̃) and q̃ = q ⊗ q(b_q + n_q). The noise of sample k is a pure function
/// of (Sensors::seed, k, the axis): nine Philox normal streams of their own run (gust/philox.hpp),
/// the k-th draw of each, independent of the gust's streams; k is the sample counter of the state.
/// The continuous law takes the biases only (noise has a sample instant: use the sampled
/// controller).
///
/// Outputs: `control(x)` (the CSV's fx … n, the metrics' peaks, and the u of ∫z̄ᵀz̄) is what the
/// actuators apply — the force and moment the vehicle feels.
///
/// Not real-time: a continuous law with a delay keeps its history on the heap (shared by copies of
/// the loop; the open-loop twin has none). One loop object per thread.

#include <cmath>
#include <cstdint>
#include <memory>
#include <type_traits>

#include "nlhinf/core/attitude.hpp"
#include "nlhinf/core/plant.hpp"
#include "nlhinf/gust/philox.hpp"
#include "nlhinf/sim/closed_loop.hpp"
#include "nlhinf/sim/delay_history.hpp"
#include "nlhinf/sim/loop_traits.hpp"
#include "nlhinf/sim/sampled_loop.hpp"

namespace nlhinf::sim {

/// The loop `Inner` (ClosedLoop or SampledLoop) flying a plant with actuators and a delay.
template <class Inner>
class PlantLoop {
 public:
  using InnerLoop = Inner;
  using Scalar = typename Inner::Scalar;
  using ModeType = typename Inner::ModeType;
  using GustType = typename Inner::GustType;
  using Mode = ModeType;
  static constexpr bool is_sampled = detail::is_sampled_loop<Inner>::value;
  static constexpr bool is_plant_loop = true;
  static constexpr int inner_size = Inner::size;
  static constexpr int actuator_index = inner_size;
  static constexpr int actuator_rate_index = inner_size + 6;
  static constexpr int clock_index = inner_size + 12;
  static constexpr int size = inner_size + 13;
  static constexpr int attitude_index = Inner::attitude_index;
  static constexpr int linear_size = Inner::linear_size;
  static constexpr int output_only_index = Inner::output_only_index;
  static constexpr int output_only_size = Inner::output_only_size;
  using State = Vector<Scalar, size>;
  using InnerState = typename Inner::State;
  using Noise = typename Inner::Noise;
  using Sample = LoopSample<Scalar>;
  using History = DelayHistory<Scalar>;

  /// The Philox run of the sensor noise (the gust's streams use run 0).
  static constexpr std::uint32_t sensor_noise_run = 0x5345;  // "SE"

  /// `inner` flying through `actuators` (valid: Actuators::valid) and the delay τ_d ≥ 0 (s), its
  /// law reading `sensors` (valid; noise only with a sampled inner loop). Allocates the history of
  /// a continuous law with τ_d > 0.
  PlantLoop(const Inner& inner, const Actuators<Scalar>& actuators, Scalar delay, const Sensors<Scalar>& sensors = {})
      : inner_(inner), actuators_(actuators), delay_(delay), sensors_(sensors) {
    for (int j = 0; j < 6; ++j) {
      order_[j] = actuators.order(j);
      if (order_[j] == ActuatorOrder::first) inverse_time_constant_[j] = Scalar(1) / actuators.time_constant(j);
      if (order_[j] == ActuatorOrder::second) {
        const Scalar w = actuators.natural_frequency(j);
        frequency_squared_[j] = w * w;
        two_zeta_frequency_[j] = Scalar(2) * actuators.damping(j) * w;
      }
    }
    if constexpr (!is_sampled) {
      if (delay > Scalar(0)) history_ = std::make_shared<History>(delay);
    }
  }

  [[nodiscard]] const Inner& inner() const noexcept { return inner_; }
  [[nodiscard]] const Actuators<Scalar>& actuators() const noexcept { return actuators_; }
  /// τ_d (s).
  [[nodiscard]] Scalar delay() const noexcept { return delay_; }
  [[nodiscard]] const Sensors<Scalar>& sensors() const noexcept { return sensors_; }
  [[nodiscard]] const MassProperties<Scalar>& body() const noexcept { return inner_.body(); }
  [[nodiscard]] const Trim<Scalar>& trim() const noexcept { return inner_.trim(); }
  [[nodiscard]] const Mode& mode() const noexcept { return inner_.mode(); }
  [[nodiscard]] const Normalization<Scalar>& normalization() const noexcept { return inner_.normalization(); }
  [[nodiscard]] const GustType& gust() const noexcept { return inner_.gust(); }
  [[nodiscard]] bool controlled() const noexcept { return inner_.controlled(); }
  /// The sample rate f_s (Hz) of a sampled-data controller.
  template <bool S = is_sampled, class = std::enable_if_t<S>>
  [[nodiscard]] Scalar sample_rate() const noexcept {
    return inner_.sample_rate();
  }

  /// The same plant with u = 0 (the open-loop twin): no history is needed.
  [[nodiscard]] PlantLoop uncontrolled() const {
    PlantLoop twin = *this;
    twin.inner_ = inner_.uncontrolled();
    twin.history_.reset();
    return twin;
  }

  /// x(0): the inner loop's, actuators at rest at a = 0, t = 0.
  [[nodiscard]] State initial_state(const Deviation<Scalar>& d) const noexcept {
    State x = State::Zero();
    x.template head<inner_size>() = inner_.initial_state(d);
    return x;
  }
  [[nodiscard]] State trim_state() const noexcept { return initial_state(Deviation<Scalar>{}); }

  [[nodiscard]] static InnerState inner_state(const State& x) noexcept { return x.template head<inner_size>(); }
  [[nodiscard]] static Deviation<Scalar> deviation(const State& x) noexcept { return Inner::deviation(inner_state(x)); }
  [[nodiscard]] static Quaternion<Scalar> attitude(const State& x) noexcept { return Inner::attitude(inner_state(x)); }
  static void normalize_attitude(State& x) noexcept {
    InnerState xi = inner_state(x);
    Inner::normalize_attitude(xi);
    x.template head<inner_size>() = xi;
  }

  // ---- the sampled-data controller (is_sampled) ----------------------------------------------

  /// A sample whose command applies at once (no delay): the inner loop's hold() on the sensors'
  /// reading.
  template <bool S = is_sampled, class = std::enable_if_t<S>>
  ControllerStatus hold(State& x) const noexcept {
    InnerState xi = inner_state(x);
    const ControllerStatus status = sensors_.ideal() ? inner_.hold(xi) : inner_.hold(xi, reading(xi));
    x.template head<inner_size>() = xi;
    return status;
  }
  /// A sample whose command arrives τ_d later: its command (counters updated, see
  /// SampledLoop::sample_command), `previous` the last one computed.
  template <bool S = is_sampled, class = std::enable_if_t<S>>
  [[nodiscard]] Vector6<Scalar> sample_command(State& x, const Vector6<Scalar>& previous) const noexcept {
    InnerState xi = inner_state(x);
    const Command<Scalar> c = inner_.sample_command(xi, previous, reading(xi));
    x.template head<inner_size>() = xi;
    Vector6<Scalar> u;
    u << c.force, c.moment;
    return u;
  }
  /// A delayed command arriving: it becomes the actuators' input.
  template <bool S = is_sampled, class = std::enable_if_t<S>>
  static void apply(State& x, const Vector6<Scalar>& u) noexcept {
    x.template segment<6>(Inner::command_index) = u;
  }
  template <bool S = is_sampled, class = std::enable_if_t<S>>
  [[nodiscard]] static SampleCounts counts(const State& x) noexcept {
    return Inner::counts(inner_state(x));
  }

  // ---- the delay history of a continuous law -------------------------------------------------

  /// The history the driver records (a continuous law with τ_d > 0), else null.
  [[nodiscard]] History* history() const noexcept { return history_.get(); }
  /// Starts a run at x(0): the history holds x(0) alone.
  void start_history(const State& x) const {
    if (!history_) return;
    history_->clear();
    record_step(x);
  }
  /// Records the accepted step that ended at x.
  void record_step(const State& x) const {
    if (!history_) return;
    const State dx = derivative(x, Noise::Zero());  // σ̇, ω̇, q̇ do not read the noise
    history_->record(x(clock_index), law_inputs(x), law_inputs(dx));
  }

  // ---- the loop ------------------------------------------------------------------------------

  /// v: the command entering the actuators at x (the delayed law's, or the held sample's).
  [[nodiscard]] Vector6<Scalar> command(const State& x) const noexcept {
    if constexpr (is_sampled) {
      return Inner::control(inner_state(x));
    } else {
      if (!inner_.controlled()) return Vector6<Scalar>::Zero();
      if (!history_ || history_->empty()) {
        if (!sensors_.has_bias()) return inner_.control(inner_state(x));
        return inner_.mode().control(Mode::state(biased(Inner::deviation(inner_state(x)))));
      }
      const typename History::Point y = history_->at(x(clock_index) - delay_);
      const Deviation<Scalar> past{y.template head<3>(), y.template segment<3>(3), y.template tail<4>()};
      return inner_.mode().control(Mode::state(sensors_.has_bias() ? biased(past) : past));
    }
  }

  /// The sensors' error of sample k: b + n_k (velocity, rate, attitude rotation vector).
  [[nodiscard]] Vector<Scalar, 9> sensor_error(std::uint64_t k) const noexcept {
    Vector<Scalar, 9> e;
    e << sensors_.velocity_bias, sensors_.rate_bias, sensors_.attitude_bias;
    if (!sensors_.has_noise()) return e;
    Vector<Scalar, 9> rms;
    rms << sensors_.velocity_noise, sensors_.rate_noise, sensors_.attitude_noise;
    for (int i = 0; i < 9; ++i) {
      if (rms(i) == Scalar(0)) continue;
      NormalStream stream(sensors_.seed, sensor_noise_run, static_cast<std::uint32_t>(i));
      stream.discard(k);
      e(i) += rms(i) * Scalar(stream.next());
    }
    return e;
  }

  /// What the actuators apply at x: the command itself on ideal channels, a_j on the others.
  [[nodiscard]] Vector6<Scalar> control(const State& x) const noexcept { return applied(x, command(x)); }

  [[nodiscard]] Vector6<Scalar> disturbance(const State& x) const noexcept {
    return inner_.disturbance(inner_state(x));
  }

  /// ẋ: the inner loop's with the applied force and moment, the actuators, ṫ = 1.
  [[nodiscard]] State derivative(const State& x, const Noise& n) const noexcept {
    const Vector6<Scalar> v = command(x);
    State dx;
    dx.template head<inner_size>() = inner_.derivative_with_command(inner_state(x), n, applied(x, v));
    for (int j = 0; j < 6; ++j) {
      const Scalar a = x(actuator_index + j), rate = x(actuator_rate_index + j);
      const Scalar limit = actuators_.rate_limit(j);  // +∞ without a rate limit
      switch (order_[j]) {
        case ActuatorOrder::ideal:
          dx(actuator_index + j) = Scalar(0);
          dx(actuator_rate_index + j) = Scalar(0);
          break;
        case ActuatorOrder::first:  // τ ȧ = v − a, |ȧ| ≤ R
          dx(actuator_index + j) = clamp((v(j) - a) * inverse_time_constant_[j], limit);
          dx(actuator_rate_index + j) = Scalar(0);
          break;
        case ActuatorOrder::second: {  // ä = ω²(v − a) − 2ζω ȧ, |ȧ| ≤ R
          Scalar acceleration = frequency_squared_[j] * (v(j) - a) - two_zeta_frequency_[j] * rate;
          // The rate stops at the limit without winding up: pushed outward, it is braked over the
          // last 1 % of R down to zero at R (a hard stop would make the right-hand side jump).
          if (acceleration * rate > Scalar(0)) acceleration *= Scalar(1) - brake(rate, limit);
          dx(actuator_index + j) = clamp(rate, limit);
          dx(actuator_rate_index + j) = acceleration;
          break;
        }
      }
    }
    dx(clock_index) = Scalar(1);
    return dx;
  }

  [[nodiscard]] PerformanceSample<Scalar> performance(const State& x) const noexcept {
    return inner_.performance(inner_state(x));
  }

  /// The loop at x (the inner loop's sample), with the applied force and moment as u.
  [[nodiscard]] Sample sample(const State& x) const noexcept {
    Sample s = inner_.sample(inner_state(x));
    s.control = control(x);
    return s;
  }

 private:
  /// The sampled controller's reading at x: the truth with the error of this sample (the k-th, k
  /// the samples taken so far).
  template <bool S = is_sampled, class = std::enable_if_t<S>>
  [[nodiscard]] Measurement<Scalar> reading(const InnerState& xi) const noexcept {
    Measurement<Scalar> m = inner_.measurement(xi);
    if (sensors_.ideal()) return m;
    const Vector<Scalar, 9> e = sensor_error(static_cast<std::uint64_t>(Inner::counts(xi).samples));
    m.velocity += e.template head<3>();
    m.body_rate += e.template segment<3>(3);
    m.attitude = quaternion_product(m.attitude, quaternion_from_rotation_vector(Vector3<Scalar>(e.template tail<3>())));
    return m;
  }
  /// The continuous law's reading of the deviation d: its biases.
  [[nodiscard]] Deviation<Scalar> biased(Deviation<Scalar> d) const noexcept {
    d.sigma += sensors_.velocity_bias;
    d.omega += sensors_.rate_bias;
    d.attitude = quaternion_product(d.attitude, quaternion_from_rotation_vector(sensors_.attitude_bias));
    return d;
  }

  [[nodiscard]] Vector6<Scalar> applied(const State& x, const Vector6<Scalar>& v) const noexcept {
    Vector6<Scalar> a = v;
    for (int j = 0; j < 6; ++j)
      if (order_[j] != ActuatorOrder::ideal) a(j) = x(actuator_index + j);
    return a;
  }
  /// 0 for |r| ≤ 0.99 R, rising linearly to 1 at |r| = R (and beyond); 0 without a limit.
  [[nodiscard]] static Scalar brake(Scalar r, Scalar limit) noexcept {
    using std::abs;
    const Scalar start = Scalar(0.99) * limit;
    if (!(abs(r) > start)) return Scalar(0);
    const Scalar b = (abs(r) - start) / (limit - start);
    return b > Scalar(1) ? Scalar(1) : b;
  }
  /// x limited to [−limit, limit].
  [[nodiscard]] static Scalar clamp(Scalar x, Scalar limit) noexcept {
    return x > limit ? limit : x < -limit ? -limit : x;
  }
  /// [σ; ω; q] of a state or of its derivative.
  [[nodiscard]] static typename History::Point law_inputs(const State& x) noexcept {
    typename History::Point y;
    y << x.template segment<6>(0), x.template segment<4>(attitude_index);
    return y;
  }

  Inner inner_;
  Actuators<Scalar> actuators_;
  Scalar delay_;
  Sensors<Scalar> sensors_;
  ActuatorOrder order_[6] = {};
  Scalar inverse_time_constant_[6] = {};
  Scalar frequency_squared_[6] = {};
  Scalar two_zeta_frequency_[6] = {};
  std::shared_ptr<History> history_;
};

}  // namespace nlhinf::sim
