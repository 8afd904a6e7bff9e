// operator_fakes.h: an in-memory operator link and a recording target for the channel tests.
#pragma once

#include <deque>
#include <vector>

#include "firmware/operator/operator_channel.h"

namespace fw::op::testing {

class FakeLink final : public hal::OperatorLink {
 public:
  Status Receive(std::uint8_t* buf, std::size_t cap, std::size_t* n) override {
    if (inbox.empty()) return Status::kWouldBlock;
    std::vector<std::uint8_t> d = std::move(inbox.front());
    inbox.pop_front();
    ++counters.rx_datagrams;
    *n = d.size();
    if (d.size() > cap) {
      ++counters.oversized;
      return Status::kCapacityExceeded;
    }
    for (std::size_t i = 0; i < d.size(); ++i) buf[i] = d[i];
    return Status::kOk;
  }
  Status Send(const std::uint8_t* data, std::size_t n) override {
    sent.emplace_back(data, data + n);
    ++counters.tx_datagrams;
    return Status::kOk;
  }
  hal::OperatorLinkCounters Counters() const override { return counters; }

  std::deque<std::vector<std::uint8_t>> inbox;
  std::vector<std::vector<std::uint8_t>> sent;
  hal::OperatorLinkCounters counters;
};

// Records what the channel asked for; "moves" counts every call that could move the robot.
class FakeTarget final : public OperatorTarget {
 public:
  Status Walk(const walking::MotionCommand& command, walking::CommandCheck* check) override {
    ++walks;
    last_kind = command.kind;
    last_vx = command.velocity.vx_mps;
    check->status = walk_status;
    return walk_status;
  }
  Status Reach(const ReachTarget& target, double) override {
    ++reaches;
    last_reach = target;
    return reach_status;
  }
  Status HoldStill(double) override {
    ++holds;
    return Status::kOk;
  }
  void Restart() override { ++restarts; }
  void Summarise(StatusReport* r) const override { r->controller_mode = 3; }
  int moves() const { return walks + reaches; }

  int walks = 0, reaches = 0, holds = 0, restarts = 0;
  walking::MotionKind last_kind = walking::MotionKind::kNone;
  double last_vx = 0.0;
  ReachTarget last_reach;
  Status walk_status = Status::kOk;
  Status reach_status = Status::kOk;
};

inline HmacKey TestKey(std::uint8_t fill = 0x5a) {
  std::uint8_t k[32];
  for (int i = 0; i < 32; ++i) k[i] = static_cast<std::uint8_t>(fill + i);
  HmacKey key;
  IgnoreStatus(key.Set(k, 32), "a 32-byte key is valid");
  return key;
}

inline std::vector<std::uint8_t> Encode(const Command& c, const HmacKey& key) {
  std::vector<std::uint8_t> b(kMaxMessageBytes);
  std::size_t n = 0;
  if (EncodeCommand(c, key, b.data(), b.size(), &n) != Status::kOk) return {};
  b.resize(n);
  return b;
}

inline Command Make(MessageType type, std::uint64_t seq) {
  Command c;
  c.type = type;
  c.seq = seq;
  return c;
}

}  // namespace fw::op::testing
