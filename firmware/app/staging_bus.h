// staging_bus.h: a CanBus in front of another that pulls received frames into a fixed stage and
// counts the expected replies, so a free-running loop knows when a cycle's replies are in.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/can_bus.h"

namespace fw::app {

// Expected traffic of one bus per cycle: one reply (id reply_id, 6 bytes, byte 0 = actuator id)
// from each listed actuator and one frame of each sensor streaming on this bus. Replies are
// counted by actuator id, so a stray reply-shaped frame (an unknown id, a repeat) cannot end the
// wait early.
struct ReplyExpectation {
  std::uint16_t reply_id = 0;
  std::uint8_t reply_len = 6;
  std::array<std::uint64_t, 4> actuators{};      // bit set for each actuator id (0..255) to wait for
  std::size_t num_sensor_ids = 0;
  std::array<std::uint16_t, 4> sensor_ids{};     // one frame of each per cycle

  void ExpectActuator(std::uint8_t id) { actuators[id / 64] |= std::uint64_t{1} << (id % 64); }
  bool expects(std::uint8_t id) const { return (actuators[id / 64] >> (id % 64)) & 1u; }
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
  // Distinct expected actuators that replied since the last Receive.
  std::size_t replies_seen() const;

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
  std::array<std::uint64_t, 4> replied_{};  // bit per actuator id seen since the last Receive
  std::array<bool, 4> sensor_seen_{};
  Status pending_status_ = Status::kOk;
  std::array<hal::CanFrame, 32> pull_buf_{};
};

}  // namespace fw::app
