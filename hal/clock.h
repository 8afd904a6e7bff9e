// clock.h: the clock interface: monotonic time and sleeping until a deadline.
#pragma once

#include "hal/status.h"
#include "hal/time.h"

namespace fw::hal {

// A monotonic clock. On the robot it is CLOCK_MONOTONIC with absolute-time sleeps; in the
// simulation it is a stepped clock that only moves when the simulation advances it (so
// SleepUntil returns at once, having set the time to the deadline).
//
// Now(): current time, ns; never decreases.
// SleepUntil(deadline_ns): returns when Now() >= deadline_ns. kOk, or kUnavailable when the
//   clock cannot sleep; a deadline in the past returns kOk at once.
//
// The controller core never reads a clock (time is an argument of its Step); only the
// composition root (firmware/app, the sim runner) holds one.
class Clock {
 public:
  virtual TimeNs Now() const = 0;
  virtual Status SleepUntil(TimeNs deadline_ns) = 0;

 protected:
  Clock() = default;
  Clock(const Clock&) = default;
  Clock& operator=(const Clock&) = default;
  ~Clock() = default;
};

}  // namespace fw::hal
