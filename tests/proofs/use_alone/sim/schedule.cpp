#include <nlhinf/sim/schedule.hpp>

[[maybe_unused]] static double use_schedule() {
  nlhinf::sim::SegmentSchedule schedule(1.0, 0.1, 0.01, 30);
  nlhinf::sim::Segment s;
  double sum = double(nlhinf::sim::output_times(1.0, 0.3).size()) + double(schedule.hold_count()) +
               schedule.tolerance() + schedule.duration() + (schedule.sample_at_start() ? 1 : 0);
  while (schedule.next(s)) sum += s.end - s.begin + double(s.interior_end - s.interior_begin);
  return sum + double(schedule.outputs().size());
}
