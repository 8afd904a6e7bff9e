// operator_channel_test.cc: the channel's safety semantics cycle by cycle (heartbeat stop, e-stop
// latch and reset, refusals after a safety stop, the safety monitor lock) against a recording
// target, and the attack/fuzz cases: random, truncated, bit-flipped, replayed, reordered,
// wrong-key and flood datagrams move nothing, crash nothing and are all counted by reason.
#include "firmware/operator/operator_channel.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/firmware/operator/operator_fakes.h"
#include "tests/support/alloc_counter.h"

namespace fw::op {
namespace {

using testing::Encode;
using testing::FakeLink;
using testing::FakeTarget;
using testing::Make;
using testing::TestKey;

constexpr std::uint32_t kTimeout = 50;  // cycles

struct Rig {
  Rig() {
    ChannelConfig c;
    c.key = TestKey();
    c.heartbeat_timeout_cycles = kTimeout;
    c.status_period_cycles = 10;
    EXPECT_EQ(ch.Configure(c, &link, &target), Status::kOk);
  }
  void Push(const Command& c) { link.inbox.push_back(Encode(c, TestKey())); }
  void Run(std::uint64_t cycles, const RobotSafety& s = {}) {
    for (std::uint64_t i = 0; i < cycles; ++i, ++cycle) ch.Poll(cycle, static_cast<hal::TimeNs>(cycle) * 1000000, s);
  }
  std::uint64_t Rejects(RejectReason r) const { return ch.stats().rejects[static_cast<std::size_t>(r)]; }
  std::uint64_t Results(CommandResult r) const { return ch.stats().results[static_cast<std::size_t>(r)]; }
  FakeLink link;
  FakeTarget target;
  OperatorChannel ch;
  std::uint64_t cycle = 1;
  std::uint64_t seq = 0;
  Command Next(MessageType t) { return Make(t, ++seq); }
};

TEST(OperatorChannel, ConfigureRefusesMissingPartsAndKey) {
  FakeLink link;
  FakeTarget target;
  OperatorChannel ch;
  ChannelConfig c;
  EXPECT_EQ(ch.Configure(c, &link, &target), Status::kInvalidInput);  // no key
  c.key = TestKey();
  EXPECT_EQ(ch.Configure(c, nullptr, &target), Status::kInvalidInput);
  EXPECT_EQ(ch.Configure(c, &link, nullptr), Status::kInvalidInput);
  c.heartbeat_timeout_cycles = 0;
  EXPECT_EQ(ch.Configure(c, &link, &target), Status::kInvalidInput);
}

TEST(OperatorChannel, WalkCommandReachesTheTargetAndStatusIsAuthenticated) {
  Rig r;
  Command w = r.Next(MessageType::kWalkVelocity);
  w.vx_mps = 0.3;
  r.Push(w);
  r.Run(10);
  EXPECT_EQ(r.target.walks, 1);
  EXPECT_EQ(r.target.last_kind, walking::MotionKind::kWalkVelocity);
  EXPECT_EQ(r.target.last_vx, 0.3);
  EXPECT_EQ(r.ch.state(), ChannelState::kActive);
  ASSERT_FALSE(r.link.sent.empty());
  Frame f;
  StatusReport s;
  const auto& last = r.link.sent.back();
  ASSERT_EQ(VerifyFrame(last.data(), last.size(), TestKey(), &f), RejectReason::kNone);
  ASSERT_EQ(DecodeStatus(f, &s), RejectReason::kNone);
  EXPECT_EQ(s.last_command_seq, 1u);
  EXPECT_EQ(s.last_command_type, static_cast<std::uint8_t>(MessageType::kWalkVelocity));
  EXPECT_EQ(s.last_command_result, static_cast<std::uint8_t>(CommandResult::kAccepted));
  EXPECT_EQ(s.controller_mode, 3);  // from the target's summary
  EXPECT_EQ(s.accepted, 1u);
}

TEST(OperatorChannel, NoHeartbeatExpectedBeforeAnOperatorWasHeard) {
  Rig r;
  r.Run(10 * kTimeout);
  EXPECT_EQ(r.ch.state(), ChannelState::kNoOperator);
  EXPECT_EQ(r.target.holds, 0);
}

TEST(OperatorChannel, HeartbeatLossStopsInTheCycleTheTimeoutPassesAndLocksMotion) {
  Rig r;
  r.Push(r.Next(MessageType::kWalkVelocity));
  const std::uint64_t heard = r.cycle;
  r.Run(1);
  // Heartbeats keep it alive.
  for (int k = 0; k < 5; ++k) {
    r.Run(kTimeout - 1);
    r.Push(r.Next(MessageType::kHeartbeat));
  }
  const std::uint64_t last = r.cycle;  // the last heartbeat is polled in this cycle
  r.Run(1);
  EXPECT_EQ(r.target.holds, 0);
  ASSERT_GT(last, heard);
  r.Run(kTimeout);  // cycles last+1 .. last+timeout: still within the timeout
  EXPECT_EQ(r.target.holds, 0);
  EXPECT_EQ(r.ch.state(), ChannelState::kActive);
  r.Run(1);  // cycle last + timeout + 1
  EXPECT_EQ(r.target.holds, 1);
  EXPECT_EQ(r.ch.state(), ChannelState::kLocked);
  EXPECT_EQ(r.ch.stop_reason(), StopReason::kHeartbeat);
  EXPECT_EQ(r.ch.stats().heartbeat_stop_cycle, last + kTimeout + 1);
  EXPECT_FALSE(r.ch.damping_requested());
  // Motion is refused until a reset, heartbeats alone do not unlock it.
  r.Push(r.Next(MessageType::kHeartbeat));
  r.Push(r.Next(MessageType::kWalkVelocity));
  r.Push(r.Next(MessageType::kReach));
  r.Run(1);
  EXPECT_EQ(r.target.moves(), 1);
  EXPECT_EQ(r.Results(CommandResult::kRefusedLocked), 2u);
  r.Push(r.Next(MessageType::kReset));
  r.Push(r.Next(MessageType::kWalkVelocity));
  r.Run(1);
  EXPECT_EQ(r.ch.state(), ChannelState::kActive);
  EXPECT_EQ(r.target.restarts, 0);  // the robot stood: no restart needed
  EXPECT_EQ(r.target.walks, 2);
}

TEST(OperatorChannel, EstopDampsInTheCycleItArrivesAndLatchesUntilReset) {
  Rig r;
  r.Push(r.Next(MessageType::kWalkVelocity));
  r.Run(5);
  r.Push(r.Next(MessageType::kEstop));
  const std::uint64_t at = r.cycle;
  r.Run(1);
  EXPECT_TRUE(r.ch.damping_requested());  // the runtime damps this very cycle's commands
  EXPECT_EQ(r.ch.stats().estop_cycle, at);
  EXPECT_EQ(r.target.holds, 1);
  // Latched: heartbeats, motion and time change nothing; the heartbeat timeout does not
  // replace the e-stop.
  for (int k = 0; k < 3; ++k) {
    r.Push(r.Next(MessageType::kWalkVelocity));
    r.Push(r.Next(MessageType::kStand));
    r.Run(3 * kTimeout);
    EXPECT_TRUE(r.ch.damping_requested());
    EXPECT_EQ(r.ch.stop_reason(), StopReason::kEstop);
  }
  EXPECT_EQ(r.target.moves(), 1);
  EXPECT_EQ(r.Results(CommandResult::kRefusedLocked), 6u);
  // A reset while the safety monitor is tripped is refused; without a trip it restarts.
  RobotSafety tripped;
  tripped.monitor_tripped = true;
  r.Push(r.Next(MessageType::kReset));
  r.Run(1, tripped);
  EXPECT_TRUE(r.ch.damping_requested());
  EXPECT_EQ(r.Results(CommandResult::kResetRefused), 1u);
  r.Push(r.Next(MessageType::kReset));
  r.Run(1);
  EXPECT_FALSE(r.ch.damping_requested());
  EXPECT_EQ(r.target.restarts, 1);
  EXPECT_EQ(r.ch.state(), ChannelState::kActive);
}

TEST(OperatorChannel, SafetyMonitorTripLocksMotionAndResetStaysRefused) {
  Rig r;
  r.Push(r.Next(MessageType::kHeartbeat));
  r.Run(1);
  RobotSafety tripped;
  tripped.monitor_tripped = true;
  tripped.trip_reason = 4;
  r.Run(1, tripped);
  EXPECT_EQ(r.ch.state(), ChannelState::kLocked);
  EXPECT_EQ(r.ch.stop_reason(), StopReason::kSafetyMonitor);
  r.Push(r.Next(MessageType::kReset));
  r.Push(r.Next(MessageType::kWalkVelocity));
  r.Run(9, tripped);
  EXPECT_EQ(r.target.moves(), 0);
  EXPECT_EQ(r.Results(CommandResult::kResetRefused), 1u);
  EXPECT_EQ(r.Results(CommandResult::kRefusedLocked), 1u);
  Frame f;
  StatusReport s;
  ASSERT_EQ(VerifyFrame(r.link.sent.back().data(), r.link.sent.back().size(), TestKey(), &f), RejectReason::kNone);
  ASSERT_EQ(DecodeStatus(f, &s), RejectReason::kNone);
  EXPECT_EQ(s.trip_reason, 4);
  EXPECT_EQ(s.stop_reason, static_cast<std::uint8_t>(StopReason::kSafetyMonitor));
  EXPECT_EQ(s.counters[CounterSlot(CommandResult::kResetRefused)], 1u);
}

TEST(OperatorChannel, BehaviourRefusalsAreCountedAndReported) {
  Rig r;
  r.target.walk_status = Status::kNotReady;
  r.Push(r.Next(MessageType::kWalkVelocity));
  r.target.reach_status = Status::kInvalidInput;
  r.Push(r.Next(MessageType::kReach));
  r.Run(1);
  EXPECT_EQ(r.Results(CommandResult::kRefusedNotReady), 1u);
  EXPECT_EQ(r.Results(CommandResult::kRefusedInvalid), 1u);
}

TEST(OperatorChannel, ReplayedAndReorderedCommandsAreDroppedAsOldSequence) {
  Rig r;
  const auto a = Encode(Make(MessageType::kWalkVelocity, 10), TestKey());
  const auto b = Encode(Make(MessageType::kWalkVelocity, 11), TestKey());
  const auto c = Encode(Make(MessageType::kWalkVelocity, 12), TestKey());
  r.link.inbox = {a, c, b, a, c};  // b arrives after c: reordered, dropped
  r.Run(1);
  EXPECT_EQ(r.target.walks, 2);
  EXPECT_EQ(r.Rejects(RejectReason::kOldSequence), 3u);
  EXPECT_EQ(r.ch.last_seq(), 12u);
}

TEST(OperatorChannel, WrongKeyAndOtherDirectionMessagesMoveNothing) {
  Rig r;
  Command w = Make(MessageType::kWalkVelocity, 100);
  r.link.inbox.push_back(Encode(w, TestKey(0x01)));
  // A status (robot -> operator) replayed at the robot, correctly signed.
  std::vector<std::uint8_t> st(kMaxMessageBytes);
  std::size_t n = 0;
  ASSERT_EQ(EncodeStatus(StatusReport{}, 500, TestKey(), st.data(), st.size(), &n), Status::kOk);
  st.resize(n);
  r.link.inbox.push_back(st);
  r.Run(1);
  EXPECT_EQ(r.target.moves(), 0);
  EXPECT_EQ(r.Rejects(RejectReason::kBadMac), 1u);
  EXPECT_EQ(r.Rejects(RejectReason::kBadType), 1u);
  EXPECT_EQ(r.ch.state(), ChannelState::kNoOperator);  // nothing authentic was heard
  EXPECT_EQ(r.ch.last_seq(), 0u);
}

TEST(OperatorChannel, FuzzRandomTruncatedAndBitFlippedDatagramsAreAllCountedNeverActedOn) {
  Rig r;
  std::mt19937_64 rng(22);
  const HmacKey key = TestKey();
  std::uint64_t pushed = 0;
  for (int round = 0; round < 2000; ++round) {
    std::vector<std::uint8_t> d;
    const int kind = round % 4;
    if (kind == 0) {  // random bytes of random length
      d.resize(rng() % (kMaxMessageBytes + 64));
      for (auto& x : d) x = static_cast<std::uint8_t>(rng());
    } else {
      Command c = Make(static_cast<MessageType>(1 + rng() % 8), 1000 + round);
      c.vx_mps = 0.2;
      c.num_steps = 1;
      d = Encode(c, key);
      if (d.empty()) continue;
      if (kind == 1) {
        d.resize(rng() % d.size());  // truncated
      } else if (kind == 2) {
        d[rng() % d.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));  // one bit flipped
      } else {
        d.insert(d.begin() + static_cast<long>(rng() % d.size()), static_cast<std::uint8_t>(rng()));  // one byte inserted
      }
    }
    r.link.inbox.push_back(d);
    ++pushed;
  }
  r.Run(pushed / kMaxDatagramsPerCycle + 2);
  EXPECT_TRUE(r.link.inbox.empty());
  EXPECT_EQ(r.ch.stats().datagrams, pushed);
  EXPECT_EQ(r.ch.stats().rejected, pushed);  // every one dropped, and counted once
  std::uint64_t sum = 0;
  for (std::size_t i = 1; i < kNumRejectReasons; ++i) sum += r.ch.stats().rejects[i];
  EXPECT_EQ(sum, pushed);
  EXPECT_EQ(r.ch.stats().authenticated, 0u);
  EXPECT_EQ(r.target.moves() + r.target.holds + r.target.restarts, 0);
  EXPECT_FALSE(r.ch.damping_requested());
  EXPECT_GT(r.Rejects(RejectReason::kBadMac), 0u);
  EXPECT_GT(r.Rejects(RejectReason::kTooShort), 0u);
  EXPECT_GT(r.Rejects(RejectReason::kBadLength), 0u);
  EXPECT_GT(r.Rejects(RejectReason::kBadMagic), 0u);
}

TEST(OperatorChannel, FloodIsBoundedPerCycleAndTheEstopBehindItStillLands) {
  Rig r;
  // 50 cycles' worth of garbage at 8x the per-cycle budget, then one e-stop.
  const std::uint64_t flood = 50 * kMaxDatagramsPerCycle;
  for (std::uint64_t i = 0; i < flood; ++i) {
    r.link.inbox.push_back(Encode(Make(MessageType::kWalkVelocity, 5 + i), TestKey(0x77)));
  }
  r.link.inbox.push_back(Encode(Make(MessageType::kEstop, 1), TestKey()));
  for (int k = 0; k < 50; ++k) {
    const std::uint64_t before = r.ch.stats().datagrams;
    r.Run(1);
    EXPECT_LE(r.ch.stats().datagrams - before, kMaxDatagramsPerCycle);  // the per-cycle cost bound
  }
  EXPECT_FALSE(r.ch.damping_requested());  // still queued behind the flood
  EXPECT_EQ(r.ch.stats().over_budget_cycles, 50u);
  r.Run(1);
  EXPECT_TRUE(r.ch.damping_requested());
  EXPECT_EQ(r.Rejects(RejectReason::kBadMac), flood);
  EXPECT_EQ(r.target.moves(), 0);
}

TEST(OperatorChannel, OversizedDatagramsFromTheLinkAreCountedTooLong) {
  Rig r;
  r.link.inbox.push_back(std::vector<std::uint8_t>(4000, 0));
  r.Run(1);
  EXPECT_EQ(r.Rejects(RejectReason::kTooLong), 1u);
}

// A link over fixed storage (the fake link's deque would allocate): replays `count` datagrams
// from `pool` in a ring.
class RingLink final : public hal::OperatorLink {
 public:
  Status Receive(std::uint8_t* buf, std::size_t cap, std::size_t* n) override {
    if (remaining == 0) return Status::kWouldBlock;
    --remaining;
    const auto& d = pool[next++ % pool_size];
    *n = d.second;
    if (d.second > cap) return Status::kCapacityExceeded;
    for (std::size_t i = 0; i < d.second; ++i) buf[i] = d.first[i];
    return Status::kOk;
  }
  Status Send(const std::uint8_t*, std::size_t) override { return Status::kOk; }
  hal::OperatorLinkCounters Counters() const override { return {}; }
  std::array<std::pair<std::array<std::uint8_t, kMaxMessageBytes>, std::size_t>, 64> pool{};
  std::size_t pool_size = 0, next = 0, remaining = 0;
};

TEST(OperatorChannel, PollAllocatesNothingWithCommandsGarbageAndStatus) {
  RingLink link;
  FakeTarget target;
  OperatorChannel ch;
  ChannelConfig c;
  c.key = TestKey();
  c.heartbeat_timeout_cycles = kTimeout;
  c.status_period_cycles = 1;
  ASSERT_EQ(ch.Configure(c, &link, &target), Status::kOk);
  const MessageType types[] = {MessageType::kHeartbeat, MessageType::kWalkVelocity, MessageType::kFootsteps,
                               MessageType::kReach, MessageType::kStop, MessageType::kStand};
  for (std::size_t i = 0; i < link.pool.size(); ++i) {
    Command cmd = Make(types[i % 6], 1 + i);
    cmd.num_steps = 3;
    std::vector<std::uint8_t> d = Encode(cmd, i % 3 == 2 ? TestKey(0x33) : TestKey());  // a third wrong-keyed
    ASSERT_FALSE(d.empty());
    std::copy(d.begin(), d.end(), link.pool[i].first.begin());
    link.pool[i].second = d.size();
  }
  link.pool_size = link.pool.size();
  link.remaining = 10000;
  test_support::AllocationCounter counter;
  for (std::uint64_t cycle = 1; cycle <= 2000; ++cycle) ch.Poll(cycle, static_cast<hal::TimeNs>(cycle) * 1000000, {});
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_EQ(ch.stats().datagrams, 10000u);
  EXPECT_GT(ch.stats().authenticated, 0u);
  EXPECT_GT(ch.stats().rejects[static_cast<std::size_t>(RejectReason::kBadMac)], 0u);
  EXPECT_EQ(ch.stats().status_sent, 2000u);
}

}  // namespace
}  // namespace fw::op
