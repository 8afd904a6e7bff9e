// frame_outbox.h: the frames the devices of one bus send in one tick, in order; the capacity is
// fixed at set-up, so a tick never allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "hal/can_frame.h"

namespace fw::sim::devices {

class FrameOutbox {
 public:
  // 128 frames: a bus carries at most seven actuators and a sensor, one reply per frame each.
  static constexpr std::size_t kDefaultCapacity = 128;

  explicit FrameOutbox(std::size_t capacity = kDefaultCapacity) : capacity_(capacity) {
    frames_.reserve(capacity);
  }
  // false, and counted in overflowed(), when full (the frame is lost).
  bool Push(const hal::CanFrame& frame) {
    if (frames_.size() >= capacity_) {
      ++overflowed_;
      return false;
    }
    frames_.push_back(frame);
    return true;
  }
  void Clear() { frames_.clear(); }
  std::span<const hal::CanFrame> frames() const { return frames_; }
  std::size_t size() const { return frames_.size(); }
  std::uint64_t overflowed() const { return overflowed_; }

 private:
  std::size_t capacity_;
  std::vector<hal::CanFrame> frames_;
  std::uint64_t overflowed_ = 0;
};

}  // namespace fw::sim::devices
