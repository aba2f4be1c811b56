#pragma once
/// @file
/// The time structure of a simulation, as a value: the output times, and the segments between the
/// instants where the right-hand side jumps — noise-hold boundaries (a new held gust sample) and
/// controller sample instants (a new held command). An integrator integrates one segment at a time
/// (a smooth right-hand side within it) and restarts at the next (docs/simulation.md, "Time
/// structure"). Not real-time (the output times are a vector).
///
///   holds      [kΔt, (k+1)Δt), Δt the hold; the last one ends at the duration T
///   samples    t_k = k/f_s (k ≥ 0) of a sampled-data controller: a sample at t = 0 before the
///              first output, and one at T when T is a sample instant
///   arrivals   t_k + τ_d, where the command of sample k reaches the plant through a transport
///              delay τ_d > 0 (none without a delay)
///   segments   the union of these grids (two boundaries within 10⁻⁹ of the shorter interval are
///              one); a segment opens a new hold (new noise) or not, and may end on a sample
///   outputs    j·output_step up to T (TimeGrid: 0.3, not 0.30000000000000004), then T itself if
///              it is not on that grid; an output within 10⁻⁹ of a step of a segment's end is that
///              end, the others lie inside a segment

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "nlhinf/sim/time_grid.hpp"

namespace nlhinf::sim {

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

/// One segment [begin, end): the right-hand side is smooth inside it.
struct Segment {
  double begin = 0;
  double end = 0;
  bool new_noise = false;          ///< a hold starts at `begin`: the next noise sample is drawn
  bool sample_at_end = false;      ///< a controller sample instant at `end` (after the step, before the output)
  bool arrival_at_end = false;     ///< a delayed command arrives at `end` (after the sample there, if any)
  std::size_t interior_begin = 0;  ///< the outputs inside (begin, end): indices [interior_begin, interior_end)
  std::size_t interior_end = 0;
  bool output_at_end = false;  ///< outputs()[interior_end] is at `end`
};

/// The segments and outputs of one simulation, in order: next() hands them out one by one.
class SegmentSchedule {
 public:
  /// For a run of `duration` (s) with outputs every `output_step`, holds of `hold` (> 0: the noise
  /// hold, or the segment length of a run without noise) and, when `sample_rate` f_s > 0 (Hz),
  /// controller samples at t_k = k/f_s (one correctly rounded division each); when also `delay`
  /// τ_d > 0 (s), the arrivals t_k + τ_d of their commands.
  SegmentSchedule(double duration, double output_step, double hold, double sample_rate = 0, double delay = 0)
      : end_(duration), outputs_(output_times(duration, output_step)), holds_(hold),
        period_(sample_rate > 0 ? 1 / sample_rate : 0), rate_(sample_rate), delay_(sample_rate > 0 ? delay : 0) {
    hold_count_ = holds_.count_to(end_);
    if (hold_count_ == 0 || std::abs(holds_.at(hold_count_) - end_) > 1e-9 * hold) ++hold_count_;
    tolerance_ = 1e-9 * std::min({hold, output_step, period_ > 0 ? period_ : hold});
  }

  /// The output times (t = 0 excluded: the driver hands x(0) out first).
  [[nodiscard]] const std::vector<double>& outputs() const noexcept { return outputs_; }
  /// Whether a controller sample is taken at t = 0, before the first output.
  [[nodiscard]] bool sample_at_start() const noexcept { return period_ > 0; }
  /// The number of holds (noise samples drawn when the run has noise).
  [[nodiscard]] std::int64_t hold_count() const noexcept { return hold_count_; }
  /// Two instants closer than this are the same instant.
  [[nodiscard]] double tolerance() const noexcept { return tolerance_; }
  /// The duration T.
  [[nodiscard]] double duration() const noexcept { return end_; }

  /// The next segment into `s`; false when the run is over.
  bool next(Segment& s) {
    if (hold_ >= hold_count_) return false;
    s.begin = t_;
    s.new_noise = new_hold_;
    const double h_end = hold_end(hold_);
    double t_end = h_end;
    if (period_ > 0) {
      const double s_end = sample_end(sample_);
      if (s_end < h_end - tolerance_) t_end = s_end;
    }
    if (delay_ > 0) {
      const double a_end = arrival(arrival_);
      if (a_end < t_end - tolerance_) t_end = a_end;
    }
    s.end = t_end;
    s.sample_at_end = period_ > 0 && std::abs(sample_end(sample_) - t_end) <= tolerance_;
    if (s.sample_at_end) ++sample_;
    s.arrival_at_end = delay_ > 0 && std::abs(arrival(arrival_) - t_end) <= tolerance_;
    if (s.arrival_at_end) ++arrival_;
    new_hold_ = std::abs(h_end - t_end) <= tolerance_;
    if (new_hold_) ++hold_;
    s.interior_begin = output_;
    while (output_ < outputs_.size() && outputs_[output_] < t_end - tolerance_) ++output_;
    s.interior_end = output_;
    s.output_at_end = output_ < outputs_.size() && std::abs(outputs_[output_] - t_end) <= tolerance_;
    if (s.output_at_end) ++output_;
    t_ = t_end;
    return true;
  }

 private:
  [[nodiscard]] double hold_end(std::int64_t k) const noexcept {
    return k + 1 >= hold_count_ ? end_ : holds_.at(k + 1);
  }
  [[nodiscard]] double sample_end(std::int64_t k) const noexcept { return static_cast<double>(k + 1) / rate_; }
  /// Where the command of sample k (taken at t_k = k/f_s) arrives.
  [[nodiscard]] double arrival(std::int64_t k) const noexcept { return static_cast<double>(k) / rate_ + delay_; }

  double end_;
  std::vector<double> outputs_;
  TimeGrid holds_;
  double period_;
  double rate_;
  double delay_;
  std::int64_t hold_count_ = 0;
  double tolerance_ = 0;
  // Where next() is.
  double t_ = 0;
  std::int64_t hold_ = 0;
  std::int64_t sample_ = 0;   // the current sample interval [t_k, t_{k+1})
  std::int64_t arrival_ = 0;  // the next command to arrive: sample k's
  std::size_t output_ = 0;
  bool new_hold_ = true;
};

}  // namespace nlhinf::sim
