#pragma once
/// @file
/// The fixed-step integrators as steppers of the simulation driver (sim/simulate.hpp): `substeps`
/// equal steps per segment, the held input constant throughout, an output inside a segment by one
/// extra step from the last step boundary to it (off the trajectory: the trajectory does not
/// depend on the output times). Two steps: classical RK4 (Rk4Step, sim/rk4_hold.hpp) and ETDRK4
/// (ExponentialStep, sim/exponential_rk4.hpp). The step budget (CvodeOptions::max_steps) counts
/// every step of the run.

#include <cmath>
#include <string>
#include <vector>

#include "nlhinf/detail/finite.hpp"
#include "nlhinf/sim/exponential_rk4.hpp"
#include "nlhinf/sim/loop_traits.hpp"
#include "nlhinf/sim/rk4_hold.hpp"
#include "nlhinf/sim/schedule.hpp"
#include "nlhinf/sim/status.hpp"

namespace nlhinf::sim {

/// Classical RK4 (rk4_step); whole segments without outputs go through rk4_hold, the real-time
/// path flight code would use (the same arithmetic).
template <class Loop>
class Rk4Step {
 public:
  using State = typename Loop::State;
  using Noise = typename Loop::Noise;
  static constexpr bool has_hold = true;

  explicit Rk4Step(const Loop& loop) noexcept : loop_(&loop) {}
  [[nodiscard]] int rhs_per_step() const noexcept { return 4; }
  [[nodiscard]] State operator()(const State& x, const Noise& n, double h) const noexcept {
    return rk4_step(*loop_, x, n, h);
  }
  [[nodiscard]] Rk4HoldResult hold(State& x, const Noise& n, double duration, int substeps) const noexcept {
    return rk4_hold(*loop_, x, n, duration, substeps);
  }

 private:
  const Loop* loop_;
};

/// ETDRK4 (ExponentialRk4) at the main step size, other sizes (a short last segment, an output
/// inside a segment) from a cache of their coefficients.
template <class Loop>
class ExponentialStep {
 public:
  using State = typename Loop::State;
  using Noise = typename Loop::Noise;
  static constexpr bool has_hold = false;

  /// Linearizes the loop at its trim for steps of h; `gust_quadrature`: exponential_rk4_gust.
  [[nodiscard]] static Result<ExponentialStep> create(const Loop& loop, double h, bool gust_quadrature) noexcept {
    Result<ExponentialRk4<Loop>> e = ExponentialRk4<Loop>::create(loop, h, gust_quadrature);
    if (!e.ok()) return e.status();
    return ExponentialStep(std::move(e).value());
  }

  [[nodiscard]] int rhs_per_step() const noexcept { return etd_.rhs_per_step(); }
  [[nodiscard]] State operator()(const State& x, const Noise& n, double h) {
    const double h0 = etd_.step_size();
    if (std::abs(h - h0) <= 1e-12 * h0) return etd_.step(x, n);
    for (const auto& c : extra_)
      if (std::abs(h - c.h) <= 1e-12 * h0) return etd_.step(x, n, c);
    extra_.push_back(etd_.coefficients(h));
    return etd_.step(x, n, extra_.back());
  }

 private:
  explicit ExponentialStep(ExponentialRk4<Loop> etd) : etd_(std::move(etd)) {}
  ExponentialRk4<Loop> etd_;
  std::vector<typename ExponentialRk4<Loop>::Coefficients> extra_;
};

/// `substeps` steps of `Step` per segment; a loop that records its steps (sim/plant_loop.hpp) is
/// handed the state after each.
template <class Loop, class Step>
class FixedStepper {
 public:
  using State = typename Loop::State;
  using Noise = typename Loop::Noise;

  FixedStepper(const Loop& loop, Step step, int substeps, long max_steps) noexcept
      : loop_(&loop), step_(std::move(step)), substeps_(substeps < 1 ? 1 : substeps), budget_(max_steps) {}

  /// Integrates x over the segment s with the input n held; sink(t, y) for each output strictly
  /// inside it. On failure x holds the last finite state.
  template <class Sink>
  [[nodiscard]] StepReport advance(State& x, const Noise& n, const Segment& s, const std::vector<double>& outputs,
                                   double tolerance, Sink& sink) {
    const double h = (s.end - s.begin) / substeps_;
    if constexpr (Step::has_hold) {
      if (s.interior_begin == s.interior_end && statistics_.steps + substeps_ <= budget_ && !records_steps()) {
        const Rk4HoldResult r = step_.hold(x, n, s.end - s.begin, substeps_);
        statistics_.steps += r.steps;
        statistics_.rhs_evaluations += long(step_.rhs_per_step()) * (r.steps + (r.ok() ? 0 : 1));
        if (!r.ok()) return failure(r.status, s.begin + r.steps * h);
        return StepReport{IntegrationStatus::ok, s.end, 0, {}};
      }
    }
    std::size_t j = s.interior_begin;
    for (int i = 0; i < substeps_; ++i) {
      const double a = s.begin + i * h;
      const double b = i + 1 == substeps_ ? s.end : s.begin + (i + 1) * h;
      while (j < s.interior_end && outputs[j] < b - tolerance) {
        const State y = step_(static_cast<const State&>(x), n, outputs[j] - a);  // off the trajectory
        statistics_.rhs_evaluations += step_.rhs_per_step();
        if (!nlhinf::detail::all_finite(y)) return failure(IntegrationStatus::non_finite_state, a);
        sink(outputs[j], y);
        ++j;
      }
      if (statistics_.steps >= budget_) return failure(IntegrationStatus::too_many_steps, a);
      const State next = step_(static_cast<const State&>(x), n, h);  // h, as rk4_hold: the same trajectory
      statistics_.rhs_evaluations += step_.rhs_per_step();
      if (!nlhinf::detail::all_finite(next)) return failure(IntegrationStatus::non_finite_state, a);
      x = next;
      ++statistics_.steps;
      if (records_steps()) record(x);
    }
    return StepReport{IntegrationStatus::ok, s.end, 0, {}};
  }

  [[nodiscard]] const SimulationStatistics& statistics() const noexcept { return statistics_; }

 private:
  [[nodiscard]] StepReport failure(IntegrationStatus status, double at) const {
    StepReport r;
    r.status = status;
    r.time = at;
    r.message = status == IntegrationStatus::too_many_steps
                    ? "step budget of " + std::to_string(budget_) + " steps used up"
                    : std::string("the state became NaN or infinite");
    return r;
  }

  /// Whether the loop records its accepted steps (a continuous law with a delay).
  [[nodiscard]] bool records_steps() const noexcept {
    if constexpr (detail::is_plant_loop<Loop>::value) {
      return loop_->history() != nullptr;
    } else {
      return false;
    }
  }
  void record(const State& x) const {
    if constexpr (detail::is_plant_loop<Loop>::value) loop_->record_step(x);
  }

  const Loop* loop_;
  Step step_;
  int substeps_;
  long budget_;
  SimulationStatistics statistics_;
};

}  // namespace nlhinf::sim
