// cycle_schedule.cc: absolute-time cycle schedule and overrun accounting.
#include "firmware/app/cycle_schedule.h"

namespace fw::app {

void CycleSchedule::Start(hal::TimeNs t0_ns, hal::TimeNs period_ns) {
  start_ns_ = t0_ns;
  period_ns_ = period_ns > 0 ? period_ns : 1;
  index_ = 0;
  stats_ = ScheduleStats{};
}

hal::TimeNs CycleSchedule::Finish(hal::TimeNs now_ns) {
  ++stats_.cycles;
  std::uint64_t next = index_ + 1;
  const hal::TimeNs next_start = start_ns_ + static_cast<hal::TimeNs>(next) * period_ns_;
  if (now_ns > next_start) {
    ++stats_.overruns;
    const hal::TimeNs over = now_ns - next_start;
    if (over > stats_.max_overrun_ns) stats_.max_overrun_ns = over;
    // First grid point strictly after now.
    const std::uint64_t first_after = static_cast<std::uint64_t>((now_ns - start_ns_) / period_ns_) + 1;
    stats_.skipped_periods += first_after - next;
    next = first_after;
  }
  index_ = next;
  return current_start();
}

void CycleSchedule::Woke(hal::TimeNs now_ns) {
  const hal::TimeNs late = now_ns - current_start();
  if (late > 0) {
    stats_.sum_wake_late_ns += late;
    if (late > stats_.max_wake_late_ns) stats_.max_wake_late_ns = late;
  }
}

}  // namespace fw::app
