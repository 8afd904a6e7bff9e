// stepped_clock.h: the simulation clock: time moves only when the simulation advances it.
#pragma once

#include "hal/clock.h"

namespace fw::hal::sim {

class SteppedClock final : public Clock {
 public:
  explicit SteppedClock(TimeNs start_ns = 0) : now_ns_(start_ns) {}
  TimeNs Now() const override { return now_ns_; }
  // Lockstep semantics: "sleeping" jumps the time to the deadline (never backwards).
  Status SleepUntil(TimeNs deadline_ns) override {
    if (deadline_ns > now_ns_) now_ns_ = deadline_ns;
    return Status::kOk;
  }
  // Moves the time forward by dt_ns; a negative dt_ns is ignored (the clock is monotonic).
  void Advance(TimeNs dt_ns) {
    if (dt_ns > 0) now_ns_ += dt_ns;
  }

 private:
  TimeNs now_ns_;
};

}  // namespace fw::hal::sim
