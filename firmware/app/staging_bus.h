// staging_bus.h: a CanBus in front of another that pulls received frames into a fixed stage and
// counts the expected replies, so a free-running loop knows when a cycle's replies are in.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/can_bus.h"

namespace fw::app {

// Expected traffic of one bus per cycle: actuator replies (id reply_id, 6 bytes) and the frames
// of the sensors streaming on this bus.
struct ReplyExpectation {
  std::uint16_t reply_id = 0;
  std::uint8_t reply_len = 6;
  std::size_t replies = 0;                       // actuator replies to wait for
  std::size_t num_sensor_ids = 0;
  std::array<std::uint16_t, 4> sensor_ids{};     // one frame of each per cycle
};

// Send passes straight through. Pull() moves whatever the inner bus holds into the stage
// (non-blocking) and counts expected frames; Receive() first pulls, then hands the stage out
// oldest first and starts a new count. A non-ok status of the inner bus (kOverflow, kBusOff,
// kUnavailable) is kept and returned by the next Receive, so nothing the drivers must see is
// lost. Counters() are the inner bus's.
class StagingBus final : public hal::CanBus {
 public:
  static constexpr std::size_t kCapacity = 256;  // frames held between two Receive calls

  void Attach(hal::CanBus* inner) { inner_ = inner; }
  void set_expectation(const ReplyExpectation& e) { expect_ = e; }
  const ReplyExpectation& expectation() const { return expect_; }

  // Pulls frames until the inner bus is empty or the stage is full. Returns the frames pulled.
  std::size_t Pull();
  // True when this cycle's expected replies and sensor frames are staged (counted since the
  // last Receive), or when nothing is expected.
  bool Complete() const;
  std::size_t replies_seen() const { return replies_seen_; }

  hal::IoResult Send(std::span<const hal::CanFrame> frames) override;
  hal::IoResult Receive(std::span<hal::CanFrame> out) override;
  hal::BusCounters Counters() const override;

 private:
  void Count(const hal::CanFrame& f);

  hal::CanBus* inner_ = nullptr;
  ReplyExpectation expect_;
  std::array<hal::CanFrame, kCapacity> stage_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::size_t replies_seen_ = 0;
  std::array<bool, 4> sensor_seen_{};
  hal::HalStatus pending_status_ = hal::HalStatus::kOk;
  std::array<hal::CanFrame, 32> pull_buf_{};
};

}  // namespace fw::app
