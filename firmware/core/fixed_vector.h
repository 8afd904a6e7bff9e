// fixed_vector.h: a vector with compile-time capacity and no heap (active sets, frame lists, logs).
#pragma once

#include <array>
#include <cstddef>

#include "hal/status.h"

namespace fw {

template <typename T, std::size_t Capacity>
class FixedVector {
 public:
  static constexpr std::size_t kCapacity = Capacity;

  // Appends a copy of value; kCapacityExceeded (and no change) when full.
  Status PushBack(const T& value) {
    if (size_ == Capacity) return Status::kCapacityExceeded;
    items_[size_++] = value;
    return Status::kOk;
  }
  // Removes the last element; does nothing when empty.
  void PopBack() {
    if (size_ > 0) --size_;
  }
  // Removes element i by moving the last element into its place (order not kept).
  void SwapRemove(std::size_t i) {
    if (i >= size_) return;
    items_[i] = items_[size_ - 1];
    --size_;
  }
  void Clear() { size_ = 0; }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == Capacity; }
  // Unchecked element access; i < size() is the caller's contract.
  T& operator[](std::size_t i) { return items_[i]; }
  const T& operator[](std::size_t i) const { return items_[i]; }
  T* begin() { return items_.data(); }
  T* end() { return items_.data() + size_; }
  const T* begin() const { return items_.data(); }
  const T* end() const { return items_.data() + size_; }

 private:
  std::array<T, Capacity> items_{};
  std::size_t size_ = 0;
};

}  // namespace fw
