#pragma once
/// @file
/// The simulation driver: integrates a closed loop (sim/closed_loop.hpp, sim/sampled_loop.hpp)
/// segment by segment (sim/schedule.hpp) with a stepper — CVODE (CvodeStepper) or a fixed-step
/// method (FixedStepper with Rk4Step or ExponentialStep) — draws one gust-noise sample per hold,
/// takes the controller's samples, and hands the state to a sink at every output time. Uses the
/// heap (the output times, CVODE): not real-time.
///
/// At every segment boundary (t > 0) q is re-normalized (the only place it is), then the stepper
/// restarts with the segment's noise; at a sample instant the sampled loop's hold(x) takes the new
/// command before the output at that instant (the hold is right-continuous: the row at t_k shows
/// the command of [t_k, t_{k+1})). With a transport delay (sim/plant_loop.hpp) the command of a
/// sample waits in a queue until its arrival t_k + τ_d; a continuous law with a delay has each
/// accepted step recorded in its history by the stepper.

#include <cmath>
#include <deque>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "nlhinf/core/types.hpp"
#include "nlhinf/sim/cvode_integrator.hpp"
#include "nlhinf/sim/fixed_stepper.hpp"
#include "nlhinf/sim/loop_traits.hpp"
#include "nlhinf/sim/options.hpp"
#include "nlhinf/sim/schedule.hpp"
#include "nlhinf/sim/status.hpp"

namespace nlhinf::sim {

/// The schedule of a run of `loop` under `options`: holds of options.hold (without noise: one
/// output step for the fixed-step methods, the whole run as one segment for CVODE), cut at the
/// controller samples of a sampled loop and at the arrivals of its delayed commands.
template <class Loop>
[[nodiscard]] SegmentSchedule schedule_of(const Loop& loop, const SimulationOptions& options) {
  double hold = options.hold;
  if (!(hold > 0)) hold = is_fixed_step(options.method) ? options.output_step : options.duration;
  double rate = 0;
  if constexpr (detail::is_sampled_loop<Loop>::value) rate = static_cast<double>(loop.sample_rate());
  return SegmentSchedule(options.duration, options.output_step, hold, rate, detail::delay_of(loop));
}

/// The options a run of `loop` is integrated with: `options`, except that a continuous law with a
/// delay τ_d keeps every step at most τ_d long (its history must be recorded before it is read:
/// CVODE's max_step ≤ τ_d, the fixed-step methods' substeps ≥ segment/τ_d).
template <class Loop>
[[nodiscard]] SimulationOptions effective_options(const Loop& loop, SimulationOptions options) noexcept {
  const double delay = detail::history_delay_of(loop);
  if (!(delay > 0)) return options;
  if (!(options.cvode.max_step > 0) || options.cvode.max_step > delay) options.cvode.max_step = delay;
  if (is_fixed_step(options.method)) {
    const double segment = options.hold > 0 ? options.hold : options.output_step;
    const double needed = std::ceil(segment / delay - 1e-9);
    if (needed > options.substeps) options.substeps = needed > 1e6 ? 1000000 : static_cast<int>(needed);
  }
  return options;
}

/// Integrates `loop` from x (in: x(0); out: x(T), or the last state reached on failure) over
/// `schedule` with `stepper`. `noise()` returns the next held noise sample (called once per hold,
/// in order); `sink(t, x)` receives x(t) at t = 0 and at every output time.
template <class Loop, class Stepper, class NoiseSource, class Sink>
[[nodiscard]] SimulationReport integrate(const Loop& loop, typename Loop::State& x, SegmentSchedule schedule,
                                         Stepper& stepper, NoiseSource&& noise, Sink&& sink) {
  using State = typename Loop::State;
  SimulationReport report;
  // A sampled loop with a delay: the commands on their way (FIFO), the last one computed.
  constexpr bool queues_commands = detail::is_plant_loop<Loop>::value && detail::is_sampled_loop<Loop>::value;
  [[maybe_unused]] const bool delayed = queues_commands && detail::delay_of(loop) > 0;
  std::deque<Vector6<typename Loop::Scalar>> pending;
  Vector6<typename Loop::Scalar> last = Vector6<typename Loop::Scalar>::Zero();
  const auto take_sample = [&]([[maybe_unused]] State& y) {
    if constexpr (queues_commands) {
      if (delayed) {
        last = loop.sample_command(y, last);
        pending.push_back(last);
        return;
      }
    }
    if constexpr (detail::is_sampled_loop<Loop>::value) (void)loop.hold(y);
  };
  // The oldest command on its way becomes the held one (and, when it arrives, leaves the queue).
  const auto apply_oldest = [&]([[maybe_unused]] State& y, [[maybe_unused]] bool arrived) {
    if constexpr (queues_commands) {
      if (pending.empty()) return;
      Loop::apply(y, pending.front());
      if (arrived) pending.pop_front();
    }
  };
  const auto finish = [&](const StepReport& r) {
    report.statistics = [&] {
      SimulationStatistics st = stepper.statistics();
      st.segments = report.statistics.segments;
      return st;
    }();
    report.status = r.status;
    report.time = r.time;
    report.flag = r.ok() ? 0 : r.flag;
    report.message = r.message;
    return report;
  };
  if (schedule.sample_at_start()) {
    take_sample(x);
    apply_oldest(x, false);  // before the first arrival: the command of x(0) (sim/plant_loop.hpp)
  }
  if constexpr (detail::is_plant_loop<Loop>::value) loop.start_history(x);
  sink(0.0, static_cast<const State&>(x));
  // Drawn at the first segment (it opens a hold); zeroed so that gcc sees it initialized.
  typename Loop::Noise n = Loop::Noise::Zero();
  Segment s;
  while (schedule.next(s)) {
    if (s.new_noise) n = noise();
    if (s.begin > 0) Loop::normalize_attitude(x);
    const StepReport r = stepper.advance(x, n, s, schedule.outputs(), schedule.tolerance(), sink);
    if (!r.ok()) return finish(r);
    ++report.statistics.segments;
    if (s.sample_at_end) take_sample(x);
    if (s.arrival_at_end) apply_oldest(x, true);
    if (s.output_at_end) sink(schedule.outputs()[s.interior_end], static_cast<const State&>(x));
  }
  return finish(StepReport{IntegrationStatus::ok, schedule.duration(), 0, {}});
}

/// Integrates `loop` from x under `given` with the stepper of its method: the options of
/// effective_options(), the schedule of schedule_of(), then integrate(). Options that validate()
/// refuses, and exponential_rk4 on a loop it cannot linearize (a sampled loop, a plant loop), end
/// with status setup_failure.
template <class Loop, class NoiseSource, class Sink>
[[nodiscard]] SimulationReport simulate(const Loop& loop, typename Loop::State& x, const SimulationOptions& given,
                                        NoiseSource&& noise, Sink&& sink) {
  const auto refuse = [](const char* why) {
    SimulationReport r;
    r.status = IntegrationStatus::setup_failure;
    r.message = why;
    return r;
  };
  if (validate(given) != OptionsProblem::none) return refuse("the simulation options are invalid (sim::validate)");
  if constexpr (detail::is_sampled_loop<Loop>::value)
    if (!integrates_sampled_loops(given.method))
      return refuse("exponential_rk4 linearizes the continuous law and cannot integrate a sampled-data loop");
  if constexpr (detail::is_plant_loop<Loop>::value)
    if (is_exponential(given.method))
      return refuse("exponential_rk4 linearizes the loop without actuators or a delay and cannot integrate them");
  const SimulationOptions options = effective_options(loop, given);
  SegmentSchedule schedule = schedule_of(loop, options);
  switch (options.method) {
    case Method::adams:
    case Method::bdf: {
      CvodeStepper<Loop> stepper(loop, options.cvode,
                                 options.method == Method::bdf ? CvodeMethod::bdf : CvodeMethod::adams);
      if (!stepper.setup().ok()) {
        SimulationReport r;
        r.status = stepper.setup().status;
        r.message = stepper.setup().message;
        return r;
      }
      return integrate(loop, x, std::move(schedule), stepper, std::forward<NoiseSource>(noise),
                       std::forward<Sink>(sink));
    }
    case Method::rk4_hold: {
      FixedStepper<Loop, Rk4Step<Loop>> stepper(loop, Rk4Step<Loop>(loop), options.substeps, options.cvode.max_steps);
      return integrate(loop, x, std::move(schedule), stepper, std::forward<NoiseSource>(noise),
                       std::forward<Sink>(sink));
    }
    case Method::exponential_rk4:
    case Method::exponential_rk4_gust: {
      if constexpr (detail::is_sampled_loop<Loop>::value || detail::is_plant_loop<Loop>::value) {
        return refuse("unreachable");  // refused above; not instantiated for these loops
      } else {
        // The step of the first hold; the last, shorter one comes from the coefficient cache.
        const double hold = options.hold > 0 ? options.hold : options.output_step;
        const auto step = ExponentialStep<Loop>::create(loop, hold / options.substeps,
                                                        options.method == Method::exponential_rk4_gust);
        if (!step.ok())
          return refuse("exponential_rk4: the linearization at the trim or its matrix exponentials are not finite");
        FixedStepper<Loop, ExponentialStep<Loop>> stepper(loop, step.value(), options.substeps,
                                                          options.cvode.max_steps);
        return integrate(loop, x, std::move(schedule), stepper, std::forward<NoiseSource>(noise),
                         std::forward<Sink>(sink));
      }
    }
  }
  return refuse("unknown method");
}

}  // namespace nlhinf::sim
