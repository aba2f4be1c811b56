#pragma once
/// @file
/// The past of a continuous control law's inputs, for a transport delay: the law at time t reads
/// the vehicle at t − τ_d (sim/plant_loop.hpp). A delay is a history, not a lag: the integrator
/// records y = [σ; ω; q] and ẏ at the end of every step it accepts, and y(s) for s inside the
/// recorded span is the cubic Hermite interpolant of the two steps around s (fourth order in the
/// step size, C¹ across steps). The integrator keeps its steps at most τ_d long, so y(t − τ_d) is
/// always recorded before a step needs it (the method of steps). Before the first record (t < 0)
/// y is the first record: the vehicle sat at x(0) before the run (a delay equation's constant
/// initial function).
///
/// Not real-time: the records are on the heap. Records older than twice the delay behind the
/// newest are dropped, so the memory is that of the last 2τ_d of steps.

#include <algorithm>
#include <cstddef>
#include <vector>

#include "nlhinf/core/types.hpp"

namespace nlhinf::sim {

template <class Scalar>
class DelayHistory {
 public:
  static constexpr int size = 10;  ///< σ (3), ω (3), q (4)
  using Point = Vector<Scalar, size>;

  /// A history of the inputs delayed by τ_d > 0 (s).
  explicit DelayHistory(Scalar delay) noexcept : delay_(delay) {}

  [[nodiscard]] Scalar delay() const noexcept { return delay_; }
  [[nodiscard]] bool empty() const noexcept { return first_ == records_.size(); }
  /// The records kept (for tests of the pruning).
  [[nodiscard]] std::size_t kept() const noexcept { return records_.size() - first_; }

  /// Forgets everything (a new run).
  void clear() noexcept {
    records_.clear();
    first_ = 0;
  }

  /// Records y(t) and ẏ(t) at an accepted step's end t (t increasing; a record at the time of the
  /// last one replaces it: a restart at a segment boundary records its start again).
  void record(Scalar t, const Point& y, const Point& rate) {
    if (!empty() && !(t > records_.back().t)) {
      records_.back() = Record{t, y, rate};
      return;
    }
    records_.push_back(Record{t, y, rate});
    // Keep one record at or before t − 2τ_d: queries reach back at most 2τ_d (a step of at most
    // τ_d, delayed by τ_d).
    const Scalar keep_from = t - Scalar(2) * delay_;
    while (records_.size() - first_ > 2 && records_[first_ + 1].t <= keep_from) ++first_;
    if (first_ > 1024 && first_ * 2 > records_.size()) {
      records_.erase(records_.begin(), records_.begin() + static_cast<std::ptrdiff_t>(first_));
      first_ = 0;
    }
  }

  /// y(s): the first record before it, the Hermite interpolant inside, the last record beyond
  /// (never needed by a step no longer than τ_d). Precondition: !empty().
  [[nodiscard]] Point at(Scalar s) const noexcept {
    const Record& front = records_[first_];
    const Record& back = records_.back();
    if (!(s > front.t)) return front.y;
    if (!(s < back.t)) return back.y;
    // The first record after s (records are sorted by t).
    const auto begin = records_.begin() + static_cast<std::ptrdiff_t>(first_);
    const auto after = std::upper_bound(begin, records_.end(), s, [](Scalar v, const Record& r) { return v < r.t; });
    const Record& b = *after;
    const Record& a = *(after - 1);
    const Scalar h = b.t - a.t;
    const Scalar u = (s - a.t) / h;
    const Scalar u2 = u * u, u3 = u2 * u;
    const Scalar h00 = Scalar(2) * u3 - Scalar(3) * u2 + Scalar(1);
    const Scalar h10 = u3 - Scalar(2) * u2 + u;
    const Scalar h01 = Scalar(3) * u2 - Scalar(2) * u3;
    const Scalar h11 = u3 - u2;
    return h00 * a.y + (h10 * h) * a.rate + h01 * b.y + (h11 * h) * b.rate;
  }

 private:
  struct Record {
    Scalar t;
    Point y;
    Point rate;
  };
  Scalar delay_;
  std::vector<Record> records_;
  std::size_t first_ = 0;  ///< records before it are dropped
};

}  // namespace nlhinf::sim
