// monotonic_clock.cc: CLOCK_MONOTONIC and absolute-time sleeping.
#include "firmware/app/monotonic_clock.h"

#include <errno.h>
#include <time.h>

namespace fw::app {

hal::TimeNs MonotonicClock::Now() const {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<hal::TimeNs>(ts.tv_sec) * hal::kNsPerS + static_cast<hal::TimeNs>(ts.tv_nsec);
}

Status MonotonicClock::SleepUntil(hal::TimeNs deadline_ns) {
  if (deadline_ns <= Now()) return Status::kOk;
  const timespec ts{static_cast<time_t>(deadline_ns / hal::kNsPerS), static_cast<long>(deadline_ns % hal::kNsPerS)};
  for (int attempt = 0; attempt < 16; ++attempt) {
    const int r = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    if (r == 0) return Status::kOk;
    if (r != EINTR) return Status::kUnavailable;
  }
  return Status::kUnavailable;
}

}  // namespace fw::app
