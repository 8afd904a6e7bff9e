// staging_bus.cc: the receive stage and reply counting in front of a CAN bus.
#include "firmware/app/staging_bus.h"

namespace fw::app {
namespace {

// Which status to keep when several arrive before the next Receive (the gravest).
int Gravity(Status s) {
  switch (s) {
    case Status::kUnavailable: return 3;
    case Status::kBusOff: return 2;
    case Status::kOverflow: return 1;
    default: return 0;
  }
}

}  // namespace

void StagingBus::Count(const hal::CanFrame& f) {
  if (f.extended()) return;
  if (f.id == expect_.reply_id && f.len == expect_.reply_len) {
    const std::uint8_t id = f.data[0];
    replied_[id / 64] |= std::uint64_t{1} << (id % 64);
    return;
  }
  for (std::size_t k = 0; k < expect_.num_sensor_ids; ++k) {
    if (f.id == expect_.sensor_ids[k]) sensor_seen_[k] = true;
  }
}

std::size_t StagingBus::Pull() {
  if (inner_ == nullptr) return 0;
  std::size_t pulled = 0;
  // Bounded: each round fills the stage further or ends because the inner bus ran dry.
  for (std::size_t round = 0; round < kCapacity / pull_buf_.size() + 1 && size_ < kCapacity; ++round) {
    const std::size_t room = kCapacity - size_;
    const std::size_t want = room < pull_buf_.size() ? room : pull_buf_.size();
    const hal::IoResult r = inner_->Receive(std::span<hal::CanFrame>(pull_buf_.data(), want));
    if (Gravity(r.status) > Gravity(pending_status_)) pending_status_ = r.status;
    for (std::size_t i = 0; i < r.count; ++i) {
      stage_[(head_ + size_) % kCapacity] = pull_buf_[i];
      ++size_;
      Count(pull_buf_[i]);
    }
    pulled += r.count;
    if (r.count < want) break;
  }
  return pulled;
}

std::size_t StagingBus::replies_seen() const {
  std::size_t n = 0;
  for (std::size_t w = 0; w < replied_.size(); ++w) n += static_cast<std::size_t>(__builtin_popcountll(replied_[w] & expect_.actuators[w]));
  return n;
}

bool StagingBus::Complete() const {
  for (std::size_t w = 0; w < replied_.size(); ++w) {
    if ((replied_[w] & expect_.actuators[w]) != expect_.actuators[w]) return false;
  }
  for (std::size_t k = 0; k < expect_.num_sensor_ids; ++k) {
    if (!sensor_seen_[k]) return false;
  }
  return true;
}

hal::IoResult StagingBus::Send(std::span<const hal::CanFrame> frames) {
  if (inner_ == nullptr) return hal::IoResult{Status::kUnavailable, 0};
  return inner_->Send(frames);
}

hal::IoResult StagingBus::Receive(std::span<hal::CanFrame> out) {
  if (inner_ == nullptr) return hal::IoResult{Status::kUnavailable, 0};
  Pull();
  std::size_t n = 0;
  while (n < out.size() && size_ > 0) {
    out[n++] = stage_[head_];
    head_ = (head_ + 1) % kCapacity;
    --size_;
  }
  replied_ = {};
  sensor_seen_ = {};
  // Frames left in the stage (a caller with a small span) still belong to this cycle's count.
  for (std::size_t i = 0; i < size_; ++i) Count(stage_[(head_ + i) % kCapacity]);
  const Status status = pending_status_;
  pending_status_ = Status::kOk;
  return hal::IoResult{status, n};
}

hal::BusCounters StagingBus::Counters() const {
  return inner_ != nullptr ? inner_->Counters() : hal::BusCounters{};
}

}  // namespace fw::app
