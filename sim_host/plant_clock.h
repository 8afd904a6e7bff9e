// plant_clock.h: the simulation's clock is the plant: Now() is the plant's time, and sleeping
// until a deadline steps the plant (the devices take their frames, physics runs, the devices
// answer) tick by tick until the deadline is reached. The robot runtime loop
// (firmware/app/robot_runtime.h) runs unchanged on top of it, in lockstep and deterministically.
#pragma once

#include <cstdint>

#include "hal/clock.h"

namespace fw::sim {

class PlantClock final : public hal::Clock {
 public:
  // What SleepUntil drives: one plant tick, which ends by calling Advance(dt) on this clock.
  class Plant {
   public:
    virtual void StepTick() = 0;

   protected:
    Plant() = default;
    Plant(const Plant&) = default;
    Plant& operator=(const Plant&) = default;
    ~Plant() = default;
  };

  // Plant ticks one SleepUntil may run (a deadline further ahead is a bug in the caller).
  static constexpr int kMaxTicksPerSleep = 1 << 20;

  explicit PlantClock(Plant* plant) : plant_(plant) {}
  hal::TimeNs Now() const override { return now_ns_; }
  // Steps the plant until Now() >= deadline_ns. kOk; kUnavailable when the plant did not
  // advance the clock or kMaxTicksPerSleep ticks did not reach the deadline.
  Status SleepUntil(hal::TimeNs deadline_ns) override {
    for (int k = 0; now_ns_ < deadline_ns; ++k) {
      const hal::TimeNs before = now_ns_;
      if (k >= kMaxTicksPerSleep || plant_ == nullptr) return Status::kUnavailable;
      plant_->StepTick();
      if (now_ns_ <= before) return Status::kUnavailable;
    }
    return Status::kOk;
  }
  // Called by the plant when its physics has advanced by dt_ns (> 0).
  void Advance(hal::TimeNs dt_ns) {
    if (dt_ns > 0) now_ns_ += dt_ns;
  }

 private:
  Plant* plant_;
  hal::TimeNs now_ns_ = 0;
};

}  // namespace fw::sim
