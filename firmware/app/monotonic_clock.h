// monotonic_clock.h: the robot's clock: CLOCK_MONOTONIC with absolute-time sleeps.
#pragma once

#include "hal/clock.h"

namespace fw::app {

class MonotonicClock final : public hal::Clock {
 public:
  hal::TimeNs Now() const override;
  // clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) until the deadline; restarted after a
  // signal (at most 16 times, then kUnavailable). A deadline in the past returns at once.
  Status SleepUntil(hal::TimeNs deadline_ns) override;
};

}  // namespace fw::app
