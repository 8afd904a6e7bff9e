// cycle_schedule.h: the absolute-time cycle schedule with overrun accounting.
#pragma once

#include <cstdint>

#include "hal/time.h"

namespace fw::app {

struct ScheduleStats {
  std::uint64_t cycles = 0;           // cycles completed (Finish calls)
  std::uint64_t overruns = 0;         // cycles whose work ended after the next cycle's start
  std::uint64_t skipped_periods = 0;  // periods dropped to get back onto the grid
  hal::TimeNs max_overrun_ns = 0;     // worst end-of-work time past the next start
  hal::TimeNs max_wake_late_ns = 0;   // worst wake-up after the planned start (sleep latency)
  hal::TimeNs sum_wake_late_ns = 0;   // for the mean
};

// Cycle k starts at t0 + k * period (absolute times, so lateness never accumulates). After the
// work of a cycle, Finish(now) gives the time to sleep until: the next grid point. When the
// work ran past it (an overrun), the schedule counts it and skips to the first grid point after
// `now` instead of running late cycles back to back. Pure arithmetic (testable without a
// clock); the loop sleeps with hal::Clock::SleepUntil and reports its wake time with Woke().
class CycleSchedule {
 public:
  // period_ns > 0.
  void Start(hal::TimeNs t0_ns, hal::TimeNs period_ns);
  // Planned start of the current cycle.
  hal::TimeNs current_start() const { return start_ns_ + static_cast<hal::TimeNs>(index_) * period_ns_; }
  // Ends the current cycle at `now_ns`; returns the start of the next one (to sleep until).
  hal::TimeNs Finish(hal::TimeNs now_ns);
  // The loop woke at `now_ns` for the cycle that starts at current_start().
  void Woke(hal::TimeNs now_ns);
  const ScheduleStats& stats() const { return stats_; }
  hal::TimeNs period_ns() const { return period_ns_; }

 private:
  hal::TimeNs start_ns_ = 0;
  hal::TimeNs period_ns_ = 1;
  std::uint64_t index_ = 0;
  ScheduleStats stats_;
};

}  // namespace fw::app
