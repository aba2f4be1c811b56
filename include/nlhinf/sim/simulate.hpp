#pragma once
/// @file
/// The simulation driver: integrates a closed loop (sim/closed_loop.hpp) hold by hold with CVODE
/// (Adams or BDF) or rk4_hold, draws one gust-noise sample per hold, and hands the state to a sink
/// at every output time. Uses the heap (the output time list, CVODE): not real-time.
///
/// Time structure (docs/simulation.md):
/// - Holds: [k·Δt, (k+1)·Δt), Δt = gust.sample_time, the noise constant on each; the last hold ends
///   at the duration T. Without a gust there is no noise: CVODE integrates [0, T] as one segment,
///   rk4_hold uses holds of one output step.
/// - At every hold boundary (t > 0) q is re-normalized (the only place it is), then CVODE is
///   re-initialized with the new noise (CVodeReInit, stop time at the next boundary), or rk4_hold
///   takes `substeps` RK4 steps with the new noise.
/// - Outputs at j·output_step (TimeGrid) and at T. An output on a hold boundary (within 10⁻⁹ of a
///   step) gets the boundary state; inside a hold, CVODE's interpolant (CV_NORMAL: within its local
///   error tolerance), or for rk4_hold one extra RK4 step from the last substep boundary to the
///   output time (fourth-order, and off the trajectory: the trajectory does not depend on the
///   output times).
/// - Sampled loops (sim/sampled_loop.hpp, `Loop::is_sampled`): the controller samples the state at
///   t_k = k/f_s (k ≥ 0, f_s = loop.sample_rate()) and holds its command. The integration then
///   restarts at the union of the hold boundaries and the sample instants (two boundaries within
///   10⁻⁹ of the shorter interval are one): a new noise sample at each hold boundary, a new
///   command (loop.hold(x), from the state reached there) at each sample instant, before the
///   output at that instant (the hold is right-continuous: the row at t_k shows the command of
///   [t_k, t_{k+1})), then q re-normalized as at every boundary. The sample at t = 0 comes before
///   the first output, and one at T is taken when T is a sample instant. rk4_hold takes
///   `substeps` steps per segment between boundaries; exponential_rk4 refuses a sampled loop.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "nlhinf/detail/finite.hpp"
#include "nlhinf/sim/cvode_integrator.hpp"
#include "nlhinf/sim/exponential_rk4.hpp"
#include "nlhinf/sim/rk4_hold.hpp"
#include "nlhinf/sim/status.hpp"
#include "nlhinf/sim/time_grid.hpp"

namespace nlhinf::sim {

/// The integrators of simulation.method.
enum class Method {
  adams,            ///< CVODE Adams–Moulton (variable step and order)
  bdf,              ///< CVODE BDF (variable step and order)
  rk4_hold,         ///< classical RK4, `substeps` equal steps per hold
  exponential_rk4,  ///< ETDRK4 on the trim linearization (sim/exponential_rk4.hpp), `substeps` per hold
  /// exponential_rk4 with the gust-only forcing (Eq. 56 with the vehicle at the trim) integrated by
  /// quadrature (ExponentialRk4::step_with_gust_quadrature), `substeps` per hold
  exponential_rk4_gust,
};

/// How to integrate.
struct SimulationOptions {
  double duration = 1;       ///< T (s)
  double output_step = 0.1;  ///< output every output_step (s)
  double hold = 0;           ///< noise hold Δt (s); 0 = no gust noise
  Method method = Method::adams;
  int substeps = 4;    ///< rk4_hold, exponential_rk4(_gust): steps per hold
  CvodeOptions cvode;  ///< CVODE tolerances and limits; cvode.max_steps bounds rk4_hold's steps too
};

/// Counters of a whole integration.
struct SimulationStatistics {
  long steps = 0;                           ///< integrator steps (RK4 substeps, or CVODE internal steps)
  long rhs_evaluations = 0;                 ///< right-hand sides, all purposes (CVODE's Jacobian ones included)
  long jacobian_rhs_evaluations = 0;        ///< CVODE BDF: right-hand sides for difference-quotient Jacobians
  long holds = 0;                           ///< hold intervals integrated
  long restarts = 0;                        ///< CVODE re-initializations
  long error_test_failures = 0;             ///< CVODE
  long nonlinear_convergence_failures = 0;  ///< CVODE
};

/// How a simulation ended.
struct SimulationReport {
  IntegrationStatus status = IntegrationStatus::ok;
  double time = 0;      ///< time reached (the duration when ok)
  int flag = 0;         ///< CVODE's flag of a CVODE failure, else 0
  std::string message;  ///< what failed, empty when ok
  SimulationStatistics statistics;

  [[nodiscard]] bool ok() const noexcept { return status == IntegrationStatus::ok; }
};

namespace detail {
/// True for systems with sim::ClosedLoop's state layout (vehicle, gust filter, quadratures), which
/// exponential_rk4 needs to split off its linear part.
template <class System, class = void>
struct has_loop_layout : std::false_type {};
template <class System>
struct has_loop_layout<System, std::void_t<decltype(System::gust_index), decltype(System::gust_size)>>
    : std::true_type {};

/// True for sampled-data loops (sim/sampled_loop.hpp): hold(x) at every sample instant.
template <class System, class = void>
struct is_sampled_loop : std::false_type {};
template <class System>
struct is_sampled_loop<System, std::void_t<decltype(System::is_sampled)>> : std::bool_constant<System::is_sampled> {};

/// exponential_rk4's integrator and coefficient types, or placeholders for other systems.
template <class System, bool enabled = has_loop_layout<System>::value>
struct exponential_types {  // placeholders
  using integrator = int;
  using coefficients = int;
};
template <class System>
struct exponential_types<System, true> {
  using integrator = ExponentialRk4<System>;
  using coefficients = typename ExponentialRk4<System>::Coefficients;
};
}  // namespace detail

/// The output times in (0, T]: j·output_step up to T, then T itself if it is not on that grid.
[[nodiscard]] inline std::vector<double> output_times(double duration, double output_step) {
  const TimeGrid grid(output_step);
  const std::int64_t n = grid.count_to(duration);
  std::vector<double> times;
  times.reserve(static_cast<std::size_t>(n) + 1);
  for (std::int64_t j = 1; j <= n; ++j) times.push_back(grid.at(j));
  if (times.empty() || std::abs(times.back() - duration) > 1e-9 * output_step) times.push_back(duration);
  return times;
}

/// Integrates `loop` from x (in: x(0); out: x(T), or the last state reached on failure) under
/// `options`. `noise()` returns the next held noise sample (called once per hold, in order);
/// `sink(t, x)` receives x(t) at t = 0 and at every output time.
///
/// `with_exponential = false` leaves the exponential_rk4 path out (it is then refused with a status):
/// callers that never use it save its compilation (several seconds per loop type).
template <bool with_exponential = true, class Loop, class NoiseSource, class Sink>
[[nodiscard]] SimulationReport simulate(const Loop& loop, typename Loop::State& x, const SimulationOptions& options,
                                        NoiseSource&& noise, Sink&& sink) {
  using State = typename Loop::State;
  using Noise = typename Loop::Noise;
  SimulationReport report;
  const double end = options.duration;
  const std::vector<double> outputs = output_times(end, options.output_step);

  // The hold grid: the gust sample time; without noise, one segment (CVODE) or output steps (RK4).
  const bool fixed_step = options.method == Method::rk4_hold || options.method == Method::exponential_rk4 ||
                          options.method == Method::exponential_rk4_gust;
  double hold = options.hold;
  if (!(hold > 0)) hold = fixed_step ? options.output_step : end;
  const TimeGrid holds(hold);
  std::int64_t hold_count = holds.count_to(end);
  if (hold_count == 0 || std::abs(holds.at(hold_count) - end) > 1e-9 * hold) ++hold_count;
  const auto hold_end = [&](std::int64_t k) { return k + 1 >= hold_count ? end : holds.at(k + 1); };

  // Sample instants of a sampled loop, t_k = k/f_s (one correctly rounded division each).
  constexpr bool sampled = detail::is_sampled_loop<Loop>::value;
  double sample_rate = 0;
  if constexpr (sampled) sample_rate = static_cast<double>(loop.sample_rate());
  const double period = sampled && sample_rate > 0 ? 1 / sample_rate : 0;
  const double tolerance = 1e-9 * std::min({hold, options.output_step, period > 0 ? period : hold});
  std::int64_t sample_index = 0;  // the current sample interval [t_k, t_{k+1})
  const auto sample_end = [&](std::int64_t k) { return static_cast<double>(k + 1) / sample_rate; };
  // The segments: [t, segment_end(k)) inside hold k, cut at the next sample instant. After a
  // segment, next_segment() says whether it ended its hold (new noise) and steps the sample index.
  const auto segment_end = [&](std::int64_t k) {
    const double h_end = hold_end(k);
    if (period > 0) {
      const double s_end = sample_end(sample_index);
      if (s_end < h_end - tolerance) return s_end;
    }
    return h_end;
  };
  bool new_sample = false;
  const auto next_segment = [&](std::int64_t k, double reached) {
    if (period > 0 && std::abs(sample_end(sample_index) - reached) <= tolerance) {
      ++sample_index;
      new_sample = true;
    }
    return std::abs(hold_end(k) - reached) <= tolerance;
  };
  const auto take_sample = [&](State& y) {
    if constexpr (sampled) {
      if (new_sample) (void)loop.hold(y);
    } else {
      (void)y;
    }
    new_sample = false;
  };

  if (period > 0) {
    new_sample = true;
    take_sample(x);  // t_0 = 0
  }
  sink(0.0, static_cast<const State&>(x));
  std::size_t j = 0;  // next output
  double t = 0;
  Noise n{};
  bool new_hold = true;
  // A segment [t, segment_end(k)) starts with a new noise sample when it opens a hold, and with q
  // re-normalized at every boundary; it ends by moving to the next hold and/or sample (the new
  // command, before the output at that instant: the hold is right-continuous), then the output.
  const auto begin_segment = [&](std::int64_t k) {
    if (new_hold) n = noise();
    if (t > 0) Loop::normalize_attitude(x);
    return segment_end(k);
  };
  const auto end_segment = [&](std::int64_t& k, double t_end) {
    t = t_end;
    new_hold = next_segment(k, t_end);
    if (new_hold) ++k;
    take_sample(x);
    if (j < outputs.size() && std::abs(outputs[j] - t_end) <= tolerance) {
      sink(outputs[j], static_cast<const State&>(x));
      ++j;
    }
  };

  if (fixed_step) {
    const int substeps = options.substeps < 1 ? 1 : options.substeps;
    const long budget = options.cvode.max_steps;
    SimulationStatistics& st = report.statistics;
    const auto fail = [&](IntegrationStatus status, double at, const char* what = nullptr) {
      report.status = status;
      report.time = at;
      report.message = what != nullptr ? std::string(what)
                       : status == IntegrationStatus::too_many_steps
                           ? "step budget of " + std::to_string(budget) + " steps used up"
                           : std::string("the state became NaN or infinite");
      return report;
    };

    // The step: classical RK4, or ETDRK4 with its coefficients for the step size (the main one
    // hold/substeps, others cached: a shorter last hold, outputs inside holds).
    const bool exponential =
        options.method == Method::exponential_rk4 || options.method == Method::exponential_rk4_gust;
    constexpr bool layout = with_exponential && detail::has_loop_layout<Loop>::value;
    using Types = detail::exponential_types<Loop, layout>;
    using Exponential = typename Types::integrator;
    Exponential etd{};
    int rhs_per_step = 4;  // right-hand sides per step (exponential_rk4_gust: + its quadrature nodes)
    std::vector<typename Types::coefficients> extra;
    if (exponential) {
      if constexpr (layout) {
        const auto created = Exponential::create(loop, hold / substeps, options.method == Method::exponential_rk4_gust);
        if (!created.ok())
          return fail(IntegrationStatus::non_finite_state, 0.0,
                      "exponential_rk4: the linearization at the trim or its matrix exponentials are not finite");
        etd = created.value;
        rhs_per_step = etd.rhs_per_step();
      } else {
        return fail(IntegrationStatus::non_finite_state, 0.0,
                    "exponential_rk4 needs a sim::ClosedLoop and simulate<true> (the default)");
      }
    }
    const auto advance = [&](const State& y, const Noise& held, double h) -> State {
      if constexpr (layout) {
        if (exponential) {
          const double h0 = etd.step_size();
          if (std::abs(h - h0) <= 1e-12 * h0) return etd.step(y, held);
          for (const auto& c : extra)
            if (std::abs(h - c.h) <= 1e-12 * h0) return etd.step(y, held, c);
          extra.push_back(etd.coefficients(h));
          return etd.step(y, held, extra.back());
        }
      }
      return rk4_step(loop, y, held, h);
    };

    for (std::int64_t k = 0; k < hold_count;) {
      const double t_end = begin_segment(k);
      const double h = (t_end - t) / substeps;
      const bool interior_output = j < outputs.size() && outputs[j] < t_end - tolerance;
      if (!exponential && !interior_output && st.steps + substeps <= budget) {
        const Rk4HoldResult r = rk4_hold(loop, x, n, t_end - t, substeps);  // the real-time path
        st.steps += r.steps;
        st.rhs_evaluations += 4L * (r.steps + (r.ok() ? 0 : 1));
        if (!r.ok()) return fail(r.status, t + r.steps * h);
      } else {
        for (int i = 0; i < substeps; ++i) {
          const double a = t + i * h;
          const double b = i + 1 == substeps ? t_end : t + (i + 1) * h;
          while (j < outputs.size() && outputs[j] < b - tolerance) {
            const State y = advance(static_cast<const State&>(x), n, outputs[j] - a);  // off the trajectory
            st.rhs_evaluations += rhs_per_step;
            if (!nlhinf::detail::all_finite(y)) return fail(IntegrationStatus::non_finite_state, a);
            sink(outputs[j], y);
            ++j;
          }
          if (st.steps >= budget) return fail(IntegrationStatus::too_many_steps, a);
          const State next =
              advance(static_cast<const State&>(x), n, h);  // h, as rk4_hold: bitwise the same trajectory
          st.rhs_evaluations += rhs_per_step;
          if (!nlhinf::detail::all_finite(next)) return fail(IntegrationStatus::non_finite_state, a);
          x = next;
          ++st.steps;
        }
      }
      ++st.holds;
      end_segment(k, t_end);
    }
    report.time = t;
    return report;
  }

  CvodeOptions cvode = options.cvode;
  cvode.method = options.method == Method::bdf ? CvodeMethod::bdf : CvodeMethod::adams;
  CvodeIntegrator<Loop> integrator(loop, cvode);
  const auto finish = [&](const CvodeReport& r) {
    const CvodeStatistics s = integrator.statistics();
    report.statistics.steps = s.steps;
    report.statistics.rhs_evaluations = s.rhs_evaluations + s.jacobian_rhs_evaluations;
    report.statistics.jacobian_rhs_evaluations = s.jacobian_rhs_evaluations;
    report.statistics.restarts = s.restarts;
    report.statistics.error_test_failures = s.error_test_failures;
    report.statistics.nonlinear_convergence_failures = s.nonlinear_convergence_failures;
    report.status = r.status;
    report.time = r.time;
    report.flag = r.ok() ? 0 : r.flag;
    report.message = r.message;
    return report;
  };
  if (!integrator.setup().ok()) return finish(integrator.setup());
  for (std::int64_t k = 0; k < hold_count;) {
    const double t_end = begin_segment(k);
    CvodeReport r = integrator.restart(t, x, n);
    if (!r.ok()) return finish(r);
    for (;;) {
      r = integrator.step(t_end);
      if (!r.ok()) return finish(r);
      const bool at_end = r.flag == CV_TSTOP_RETURN || r.time >= t_end;
      const double reached = at_end ? t_end - tolerance : r.time;
      while (j < outputs.size() && outputs[j] <= reached && outputs[j] < t_end - tolerance) {
        State y = x;                                // (filled by interpolate; initialized for -Wmaybe-uninitialized)
        r = integrator.interpolate(outputs[j], y);  // CVODE's interpolant, within its tolerance
        if (!r.ok()) return finish(r);
        sink(outputs[j], static_cast<const State&>(y));
        ++j;
      }
      if (at_end) break;
    }
    integrator.state(x);
    ++report.statistics.holds;
    end_segment(k, t_end);
  }
  CvodeReport done;
  done.time = t;
  return finish(done);
}

}  // namespace nlhinf::sim
