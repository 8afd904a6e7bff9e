// frame_queue.h: a fixed-capacity FIFO ring of CAN frames (no heap).
#pragma once

#include <array>
#include <cstddef>

#include "hal/can_frame.h"

namespace fw::hal::sim {

template <std::size_t Capacity>
class FrameQueue {
 public:
  static constexpr std::size_t kCapacity = Capacity;

  // Appends a copy; false (and no change) when full.
  bool Push(const CanFrame& frame) {
    if (size_ == Capacity) return false;
    items_[(head_ + size_) % Capacity] = frame;
    ++size_;
    return true;
  }
  // Removes the oldest frame into *out; false when empty.
  bool Pop(CanFrame* out) {
    if (size_ == 0) return false;
    *out = items_[head_];
    head_ = (head_ + 1) % Capacity;
    --size_;
    return true;
  }
  void Clear() { head_ = size_ = 0; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

 private:
  std::array<CanFrame, Capacity> items_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace fw::hal::sim
