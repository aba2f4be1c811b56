#pragma once
/// @file
/// The closed loop with the flight-software controller in it: a sim::ClosedLoop whose control is
/// computed by a SampledController (control/sampled_controller.hpp) from the state at each sample
/// instant t_k = k/f_s and held (zero-order hold) until t_{k+1}, with the controller's per-axis
/// saturation. Real-time grade like closed_loop.hpp (Eigen and nlhinf only, noexcept, no heap).
///
/// State: the ClosedLoop's state x_c (layout of closed_loop.hpp, size `continuous_size`) followed by
///
///   index                  content
///   command_index + 0-5    the held command u = [u_σ; u_ω] (physical), constant between samples
///   counter_index + 0      samples taken (the controller's update count)
///   counter_index + 1      samples with at least one saturated axis
///   counter_index + 2      samples whose measurement the controller rejected
///
/// all with zero derivative, so any integrator carries them unchanged between samples; only
/// hold(x) (called by the simulation driver at every sample instant) changes them. Between samples
/// the plant is the ClosedLoop's right-hand side with the held u in place of the law's, so the
/// ∫z̄ᵀz̄ integral gets ρu²ūᵀū of the held ū (ERRATA 14): every metric of the continuous loop is
/// defined the same way.
///
/// The driver restarts its integrator at the union of noise-hold and sample boundaries;
/// exponential_rk4 (which linearizes a ClosedLoop about the trim with the law inside) refuses
/// this loop.

#include <cmath>
#include <limits>

#include "nlhinf/control/sampled_controller.hpp"
#include "nlhinf/sim/closed_loop.hpp"

namespace nlhinf::sim {

/// Sample counts of a sampled-loop state.
struct SampleCounts {
  double samples = 0;    ///< controller updates
  double saturated = 0;  ///< updates with at least one clamped axis
  double rejected = 0;   ///< updates whose measurement was rejected
};

/// The closed loop of `Mode` and `Gust` with SampledController<Mode> in place of the continuous law.
template <class Mode, class Gust>
class SampledLoop {
 public:
  using Continuous = ClosedLoop<Mode, Gust>;
  using Scalar = typename Continuous::Scalar;
  using ModeType = Mode;
  using GustType = Gust;
  using Controller = SampledController<Mode>;
  static constexpr bool is_sampled = true;  ///< the driver calls hold(x) at t_k = k/sample_rate()
  static constexpr int attitude_index = Continuous::attitude_index;
  static constexpr int linear_size = Continuous::linear_size;  ///< as the continuous loop's
  static constexpr int continuous_size = Continuous::size;
  static constexpr int command_index = continuous_size;
  static constexpr int counter_index = continuous_size + 6;
  static constexpr int size = continuous_size + 9;
  static constexpr int output_only_index = Continuous::output_only_index;
  static constexpr int output_only_size = Continuous::output_only_size;
  using State = Vector<Scalar, size>;
  using Noise = typename Continuous::Noise;
  using Sample = LoopSample<Scalar>;

  /// `loop` the continuous loop (vehicle, trim, mode, gust model, normalization); `controller`
  /// the sampled law that replaces the loop's law (normally built from loop.mode()); sample rate
  /// f_s > 0 (Hz).
  SampledLoop(const Continuous& loop, const Controller& controller, Scalar sample_rate) noexcept
      : open_(loop.uncontrolled()), controller_(controller), sample_rate_(sample_rate) {}

  [[nodiscard]] Scalar sample_rate() const noexcept { return sample_rate_; }
  [[nodiscard]] const Controller& controller() const noexcept { return controller_; }
  [[nodiscard]] const MassProperties<Scalar>& body() const noexcept { return open_.body(); }
  [[nodiscard]] const Trim<Scalar>& trim() const noexcept { return open_.trim(); }
  [[nodiscard]] const Mode& mode() const noexcept { return open_.mode(); }
  [[nodiscard]] const Normalization<Scalar>& normalization() const noexcept { return open_.normalization(); }
  [[nodiscard]] const Gust& gust() const noexcept { return open_.gust(); }
  /// False for the open-loop twin (every sample holds u = 0).
  [[nodiscard]] bool controlled() const noexcept { return controlled_; }

  /// The same loop with u = 0 at every sample.
  [[nodiscard]] SampledLoop uncontrolled() const noexcept {
    SampledLoop twin = *this;
    twin.controlled_ = false;
    return twin;
  }

  /// x(0) as the continuous loop's, held command and counters zero (the driver takes the first
  /// sample at t = 0 before the first output).
  [[nodiscard]] State initial_state(const Deviation<Scalar>& d) const noexcept {
    State x = State::Zero();
    x.template head<continuous_size>() = open_.initial_state(d);
    return x;
  }
  [[nodiscard]] State trim_state() const noexcept { return initial_state(Deviation<Scalar>{}); }

  /// The continuous loop's part of x.
  [[nodiscard]] static typename Continuous::State continuous_state(const State& x) noexcept {
    return x.template head<continuous_size>();
  }
  [[nodiscard]] static Deviation<Scalar> deviation(const State& x) noexcept {
    return Continuous::deviation(continuous_state(x));
  }
  [[nodiscard]] static Quaternion<Scalar> attitude(const State& x) noexcept {
    return Continuous::attitude(continuous_state(x));
  }
  static void normalize_attitude(State& x) noexcept {
    typename Continuous::State xc = continuous_state(x);
    Continuous::normalize_attitude(xc);
    x.template head<continuous_size>() = xc;
  }

  /// What the sensors read at x: Σ = Σ0 + σ, Ω = Ω0 + ω, q.
  [[nodiscard]] Measurement<Scalar> measurement(const State& x) const noexcept {
    const Deviation<Scalar> d = deviation(x);
    Measurement<Scalar> m;
    m.velocity = trim().velocity + d.sigma;
    m.body_rate = trim().body_rate + d.omega;
    m.attitude = d.attitude;
    return m;
  }

  /// The sample at this instant: the controller's command from measurement(x) replaces the held
  /// one (the previous held command is what a rejected measurement keeps), counters updated.
  /// Returns the controller's status word (clean for the open-loop twin).
  ControllerStatus hold(State& x) const noexcept { return hold(x, measurement(x)); }

  /// The same with the sensors' reading m instead of measurement(x) (sensor errors:
  /// sim/plant_loop.hpp).
  ControllerStatus hold(State& x, const Measurement<Scalar>& m) const noexcept {
    Command<Scalar> previous;
    previous.force = x.template segment<3>(command_index);
    previous.moment = x.template segment<3>(command_index + 3);
    Command<Scalar> c;  // zero, clean: the twin
    if (controlled_) c = controller_.compute(m, previous);
    x.template segment<3>(command_index) = c.force;
    x.template segment<3>(command_index + 3) = c.moment;
    x(counter_index + 0) += Scalar(1);
    if (c.status.any_saturated()) x(counter_index + 1) += Scalar(1);
    if (c.status.rejected()) x(counter_index + 2) += Scalar(1);
    return c.status;
  }

  /// The sample at this instant when its command reaches the plant later (a transport delay,
  /// sim/plant_loop.hpp): the controller's command from the reading m, `previous` the last one
  /// computed (what a rejected measurement keeps); the counters of x are updated, the held command
  /// is not (apply() does that when the command arrives).
  [[nodiscard]] Command<Scalar> sample_command(State& x, const Vector6<Scalar>& previous,
                                               const Measurement<Scalar>& m) const noexcept {
    Command<Scalar> last;
    last.force = previous.template head<3>();
    last.moment = previous.template tail<3>();
    Command<Scalar> c;  // zero, clean: the twin
    if (controlled_) c = controller_.compute(m, last);
    x(counter_index + 0) += Scalar(1);
    if (c.status.any_saturated()) x(counter_index + 1) += Scalar(1);
    if (c.status.rejected()) x(counter_index + 2) += Scalar(1);
    return c;
  }

  /// Makes u the held command of x (a delayed command arriving).
  static void apply(State& x, const Vector6<Scalar>& u) noexcept { x.template segment<6>(command_index) = u; }

  /// The held command u at x.
  [[nodiscard]] static Vector6<Scalar> control(const State& x) noexcept { return x.template segment<6>(command_index); }

  /// Sample counts at x.
  [[nodiscard]] static SampleCounts counts(const State& x) noexcept {
    return SampleCounts{double(x(counter_index)), double(x(counter_index + 1)), double(x(counter_index + 2))};
  }

  [[nodiscard]] Vector6<Scalar> disturbance(const State& x) const noexcept {
    return open_.disturbance(continuous_state(x));
  }

  /// ẋ with the command held: Eq. (14) with the held u + d (ClosedLoop::derivative_with_command).
  [[nodiscard]] State derivative(const State& x, const Noise& n) const noexcept {
    return derivative_with_command(x, n, control(x));
  }

  /// ẋ with the force and moment u applied instead of the held command (actuators between the
  /// two: sim/plant_loop.hpp).
  [[nodiscard]] State derivative_with_command(const State& x, const Noise& n, const Vector6<Scalar>& u) const noexcept {
    State dx;
    dx.template head<continuous_size>() = open_.derivative_with_command(continuous_state(x), n, u);
    dx.template tail<9>().setZero();
    return dx;
  }

  [[nodiscard]] PerformanceSample<Scalar> performance(const State& x) const noexcept {
    return open_.performance(continuous_state(x));
  }

  /// The loop at x, as ClosedLoop::sample, with the held command as u.
  [[nodiscard]] Sample sample(const State& x) const noexcept {
    Sample s = open_.sample(continuous_state(x));
    s.control = control(x);
    return s;
  }

 private:
  Continuous open_;  // the loop at u = 0: the held command is added in derivative()
  Controller controller_;
  Scalar sample_rate_;
  bool controlled_ = true;
};

}  // namespace nlhinf::sim
