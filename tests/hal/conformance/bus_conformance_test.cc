// bus_conformance_test.cc: the hal::CanBus contract (hal/can_bus.h), checked on every back end:
// ordering, batch limits, invalid frames, a full queue, idle receive, error frames (bus-off),
// extended, remote and FD frames, timestamps, counters, no allocation.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "tests/hal/conformance/bus_pair.h"
#include "tests/support/alloc_counter.h"

namespace fw::conformance {
namespace {

using hal::BusState;
using hal::CanFrame;
using fw::Status;
using hal::IoResult;

// A classic frame whose payload carries a 32-bit sequence number (little-endian) and a pattern.
CanFrame SeqFrame(std::uint32_t seq, std::uint32_t id, std::uint8_t len = 8) {
  CanFrame f;
  f.id = id;
  f.len = len;
  for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(0xA5 ^ (i * 37));
  for (std::uint8_t i = 0; i < 4 && i < len; ++i) f.data[i] = static_cast<std::uint8_t>(seq >> (8 * i));
  return f;
}
std::uint32_t SeqOf(const CanFrame& f) {
  return static_cast<std::uint32_t>(f.data[0]) | (static_cast<std::uint32_t>(f.data[1]) << 8) |
         (static_cast<std::uint32_t>(f.data[2]) << 16) | (static_cast<std::uint32_t>(f.data[3]) << 24);
}

void ExpectSameFrame(const CanFrame& got, const CanFrame& want, const char* what) {
  EXPECT_EQ(got.id, want.id) << what;
  EXPECT_EQ(got.len, want.len) << what;
  EXPECT_EQ(got.flags, want.flags) << what;
  if ((want.flags & hal::kCanFlagRtr) == 0) {
    for (std::size_t i = 0; i < want.len; ++i) {
      ASSERT_EQ(got.data[i], want.data[i]) << what << " byte " << i;
    }
  }
}

// Receives from `bus` until `want` frames arrived or nothing more comes (bounded).
std::vector<CanFrame> Drain(BusPair& pair, hal::CanBus& bus, std::size_t want,
                            std::vector<Status>* statuses = nullptr) {
  std::vector<CanFrame> got;
  std::array<CanFrame, 64> buf{};
  auto receive_once = [&]() {
    const IoResult r = bus.Receive(buf);
    if (statuses != nullptr) statuses->push_back(r.status);
    for (std::size_t i = 0; i < r.count; ++i) got.push_back(buf[i]);
    return r.count;
  };
  for (int round = 0; round < 2000; ++round) {
    const std::size_t n = receive_once();
    if (got.size() >= want) break;
    if (n == 0) {
      pair.Settle(bus);
      if (receive_once() == 0) break;
    }
  }
  return got;
}

class BusConformance : public ::testing::TestWithParam<BackendSpec> {
 protected:
  void SetUp() override {
    pair_ = GetParam().make();
    ASSERT_NE(pair_, nullptr) << "back end " << GetParam().name << " did not open";
  }
  std::unique_ptr<BusPair> pair_;
};

TEST_P(BusConformance, DeliversFramesInOrderToThePeerOnlyInBothDirections) {
  std::vector<CanFrame> sent;
  for (std::uint32_t batch = 0; batch < 3; ++batch) {
    std::array<CanFrame, 20> tx{};
    for (std::uint32_t i = 0; i < tx.size(); ++i) {
      const std::uint32_t seq = batch * 20 + i;
      tx[i] = SeqFrame(seq, 0x100 + (seq * 7) % 0x80, static_cast<std::uint8_t>(4 + seq % 5));
      sent.push_back(tx[i]);
    }
    const IoResult r = pair_->a().Send(tx);
    ASSERT_EQ(r.status, Status::kOk);
    ASSERT_EQ(r.count, tx.size());
  }
  pair_->Settle(pair_->b());
  const std::vector<CanFrame> got = Drain(*pair_, pair_->b(), sent.size());
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) ExpectSameFrame(got[i], sent[i], "a->b");

  std::array<CanFrame, 1> none{};
  EXPECT_EQ(pair_->a().Receive(none).count, 0u) << "a sender does not receive its own frames";

  std::array<CanFrame, 10> back{};
  for (std::uint32_t i = 0; i < back.size(); ++i) back[i] = SeqFrame(1000 + i, 0x20 + i);
  ASSERT_EQ(pair_->b().Send(back).count, back.size());
  pair_->Settle(pair_->a());
  const std::vector<CanFrame> got_back = Drain(*pair_, pair_->a(), back.size());
  ASSERT_EQ(got_back.size(), back.size());
  for (std::size_t i = 0; i < back.size(); ++i) ExpectSameFrame(got_back[i], back[i], "b->a");
  EXPECT_EQ(pair_->b().Receive(none).count, 0u);
}

TEST_P(BusConformance, ReceiveMovesAtMostTheSpanAndKeepsTheRestInOrder) {
  std::array<CanFrame, 10> tx{};
  for (std::uint32_t i = 0; i < tx.size(); ++i) tx[i] = SeqFrame(i, 0x300);
  ASSERT_EQ(pair_->a().Send(tx).count, 10u);
  pair_->Settle(pair_->b());
  std::array<CanFrame, 3> three{};
  std::array<CanFrame, 4> four{};
  std::array<CanFrame, 100> many{};
  IoResult r = pair_->b().Receive(three);
  ASSERT_EQ(r.count, 3u);
  EXPECT_EQ(SeqOf(three[0]), 0u);
  EXPECT_EQ(SeqOf(three[2]), 2u);
  r = pair_->b().Receive(four);
  ASSERT_EQ(r.count, 4u);
  EXPECT_EQ(SeqOf(four[0]), 3u);
  EXPECT_EQ(SeqOf(four[3]), 6u);
  r = pair_->b().Receive(many);
  ASSERT_EQ(r.count, 3u);
  EXPECT_EQ(SeqOf(many[0]), 7u);
  EXPECT_EQ(SeqOf(many[2]), 9u);
  EXPECT_EQ(pair_->b().Receive(many).count, 0u);
}

TEST_P(BusConformance, EmptySpansMoveNothingAndKeepPendingFrames) {
  EXPECT_EQ(pair_->a().Send(std::span<const CanFrame>()).status, Status::kOk);
  EXPECT_EQ(pair_->a().Send(std::span<const CanFrame>()).count, 0u);
  const std::array<CanFrame, 1> one = {SeqFrame(42, 0x55)};
  ASSERT_EQ(pair_->a().Send(one).count, 1u);
  pair_->Settle(pair_->b());
  const IoResult empty = pair_->b().Receive(std::span<CanFrame>());
  EXPECT_EQ(empty.status, Status::kOk);
  EXPECT_EQ(empty.count, 0u);
  std::array<CanFrame, 4> rx{};
  const IoResult r = pair_->b().Receive(rx);
  ASSERT_EQ(r.count, 1u);
  EXPECT_EQ(SeqOf(rx[0]), 42u);
}

TEST_P(BusConformance, OneSendMovesABatchLargerThanAnyInternalChunk) {
  // 150 frames: several socket batches (hal/socketcan moves 32 per system call), below every
  // back end's receive capacity (sim: 256 frames; a default 208 KiB socket buffer: ~270).
  std::vector<CanFrame> tx;
  for (std::uint32_t i = 0; i < 150; ++i) tx.push_back(SeqFrame(i, 0x400 + i % 3));
  const IoResult r = pair_->a().Send(tx);
  ASSERT_EQ(r.status, Status::kOk);
  ASSERT_EQ(r.count, tx.size());
  pair_->Settle(pair_->b());
  std::vector<CanFrame> rx(200);
  const IoResult got = pair_->b().Receive(rx);
  EXPECT_EQ(got.status, Status::kOk);
  ASSERT_EQ(got.count, tx.size()) << "one Receive with room for all returns all";
  for (std::size_t i = 0; i < tx.size(); ++i) ASSERT_EQ(SeqOf(rx[i]), i);
}

TEST_P(BusConformance, AnInvalidFrameStopsTheBatchAfterTheValidPrefix) {
  std::array<CanFrame, 4> tx = {SeqFrame(0, 0x10), SeqFrame(1, 0x11), SeqFrame(2, 0x12), SeqFrame(3, 0x13)};
  tx[2].len = 9;  // a classic frame carries at most 8 bytes (ISO 11898-1)
  IoResult r = pair_->a().Send(tx);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_EQ(r.count, 2u);
  tx[2].len = 8;
  tx[2].id = 0x800;  // does not fit 11 bits
  r = pair_->a().Send(std::span<const CanFrame>(tx).subspan(2));
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_EQ(r.count, 0u);
  pair_->Settle(pair_->b());
  const std::vector<CanFrame> got = Drain(*pair_, pair_->b(), 3);
  ASSERT_EQ(got.size(), 2u) << "only the frames before the invalid one went out";
  EXPECT_EQ(SeqOf(got[0]), 0u);
  EXPECT_EQ(SeqOf(got[1]), 1u);
  EXPECT_EQ(pair_->a().Counters().tx_frames, 2u);
}

TEST_P(BusConformance, AFullQueueNeverBlocksAndAccountsForEveryFrame) {
  // The receiver does not drain while the sender offers far more than any queue holds. Every
  // offered frame must end up received, counted lost at the receiver (rx_overflow) or refused
  // at the sender (tx_refused); the received ones keep their order; the loss is reported with
  // kOverflow no later than the Receive that returns the first frame sent after it (SocketCAN
  // attaches the drop count to the next queued frame, SO_RXQ_OVFL; the sim reports at once).
  constexpr std::uint32_t kOffered = 3000;
  std::uint64_t accepted = 0;
  std::array<CanFrame, 50> tx{};
  for (std::uint32_t base = 0; base < kOffered; base += tx.size()) {
    for (std::uint32_t i = 0; i < tx.size(); ++i) tx[i] = SeqFrame(base + i, 0x123);
    const IoResult r = pair_->a().Send(tx);
    ASSERT_TRUE(r.status == Status::kOk || r.status == Status::kWouldBlock) << StatusName(r.status);
    accepted += r.count;
  }
  const hal::BusCounters tx_counters = pair_->a().Counters();
  EXPECT_EQ(tx_counters.tx_frames, accepted);
  EXPECT_EQ(tx_counters.tx_frames + tx_counters.tx_refused, kOffered);

  pair_->Settle(pair_->b());
  std::vector<Status> statuses;
  std::vector<CanFrame> got = Drain(*pair_, pair_->b(), kOffered, &statuses);
  EXPECT_LT(got.size(), kOffered) << "the test must overrun the receive queue";
  for (std::size_t i = 1; i < got.size(); ++i) ASSERT_LT(SeqOf(got[i - 1]), SeqOf(got[i])) << i;

  // The next frames after the gap bring the report at the latest.
  std::array<CanFrame, 5> more{};
  for (std::uint32_t i = 0; i < more.size(); ++i) more[i] = SeqFrame(kOffered + i, 0x124);
  ASSERT_EQ(pair_->a().Send(more).count, more.size());
  pair_->Settle(pair_->b());
  std::array<CanFrame, 16> rx{};
  const IoResult after = pair_->b().Receive(rx);
  statuses.push_back(after.status);
  ASSERT_EQ(after.count, more.size());
  EXPECT_EQ(SeqOf(rx[0]), kOffered);
  std::size_t overflow_reports = 0;
  for (Status s : statuses) {
    EXPECT_TRUE(s == Status::kOk || s == Status::kOverflow) << StatusName(s);
    overflow_reports += s == Status::kOverflow ? 1 : 0;
  }
  EXPECT_EQ(overflow_reports, 1u) << "one loss, one report";
  const hal::BusCounters rx_counters = pair_->b().Counters();
  EXPECT_EQ(got.size() + rx_counters.rx_overflow, accepted) << "received + lost == sent";
  EXPECT_EQ(rx_counters.rx_frames, got.size() + more.size());

  // Afterwards the bus works normally and reports no new loss.
  ASSERT_EQ(pair_->a().Send(more).count, more.size());
  pair_->Settle(pair_->b());
  const IoResult r = pair_->b().Receive(rx);
  EXPECT_EQ(r.status, Status::kOk);
  EXPECT_EQ(r.count, more.size());
  EXPECT_EQ(pair_->b().Counters().rx_overflow, rx_counters.rx_overflow);
}

TEST_P(BusConformance, ReceiveOnAnIdleBusReturnsAtOnceAndLaterFramesStillArrive) {
  std::array<CanFrame, 8> rx{};
  for (int i = 0; i < 200; ++i) {
    const IoResult r = pair_->b().Receive(rx);
    ASSERT_EQ(r.status, Status::kOk);
    ASSERT_EQ(r.count, 0u);
  }
  const std::array<CanFrame, 1> one = {SeqFrame(7, 0x77)};
  ASSERT_EQ(pair_->a().Send(one).count, 1u);
  pair_->Settle(pair_->b());
  const IoResult r = pair_->b().Receive(rx);
  EXPECT_EQ(r.status, Status::kOk);
  ASSERT_EQ(r.count, 1u);
  EXPECT_EQ(SeqOf(rx[0]), 7u);
}

TEST_P(BusConformance, ExtendedAndRemoteFramesKeepTheirFormat) {
  std::array<CanFrame, 5> tx{};
  tx[0] = SeqFrame(0, 0x1ABCDEF0);
  tx[0].flags = hal::kCanFlagExtended;
  tx[1] = SeqFrame(1, 0x000);
  tx[1].flags = hal::kCanFlagExtended;  // extended id 0 ...
  tx[2] = SeqFrame(2, 0x000);            // ... is not standard id 0
  tx[3] = SeqFrame(3, hal::kCanExtIdMask);
  tx[3].flags = hal::kCanFlagExtended;
  tx[4].id = 0x7FF;
  tx[4].len = 4;
  tx[4].flags = hal::kCanFlagRtr;  // remote request: a length code, no data
  const IoResult r = pair_->a().Send(tx);
  ASSERT_EQ(r.status, Status::kOk);
  ASSERT_EQ(r.count, tx.size());
  pair_->Settle(pair_->b());
  const std::vector<CanFrame> got = Drain(*pair_, pair_->b(), tx.size());
  ASSERT_EQ(got.size(), tx.size());
  for (std::size_t i = 0; i < tx.size(); ++i) ExpectSameFrame(got[i], tx[i], "extended/remote");
}

TEST_P(BusConformance, FdFramesOfEveryAllowedLengthRoundTripOrAreRefusedOnClassicBuses) {
  const std::array<std::uint8_t, 16> kLens = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  std::vector<CanFrame> tx;
  for (std::size_t i = 0; i < kLens.size(); ++i) {
    for (int brs = 0; brs < 2; ++brs) {
      CanFrame f;
      f.id = static_cast<std::uint32_t>(0x500 + i);
      f.len = kLens[i];
      f.flags = static_cast<std::uint8_t>(hal::kCanFlagFd | (brs ? hal::kCanFlagBrs : 0) |
                                          (i % 3 == 0 ? hal::kCanFlagExtended : 0));
      for (std::size_t k = 0; k < f.len; ++k) f.data[k] = static_cast<std::uint8_t>(k * 11 + i);
      tx.push_back(f);
    }
  }
  const IoResult r = pair_->a().Send(tx);
  if (!pair_->supports_fd()) {
    EXPECT_EQ(r.status, Status::kInvalidInput) << "an FD frame cannot go on a classic bus";
    EXPECT_EQ(r.count, 0u);
    const std::array<CanFrame, 1> classic = {SeqFrame(1, 0x501)};
    EXPECT_EQ(pair_->a().Send(classic).count, 1u) << "classic frames still go";
    return;
  }
  ASSERT_EQ(r.status, Status::kOk);
  ASSERT_EQ(r.count, tx.size());
  pair_->Settle(pair_->b());
  const std::vector<CanFrame> got = Drain(*pair_, pair_->b(), tx.size());
  ASSERT_EQ(got.size(), tx.size());
  for (std::size_t i = 0; i < tx.size(); ++i) ExpectSameFrame(got[i], tx[i], "fd");
  // Classic and FD frames mix on an FD bus.
  const std::array<CanFrame, 2> mixed = {SeqFrame(9, 0x600), tx[31]};
  ASSERT_EQ(pair_->a().Send(mixed).count, 2u);
  pair_->Settle(pair_->b());
  const std::vector<CanFrame> got_mixed = Drain(*pair_, pair_->b(), 2);
  ASSERT_EQ(got_mixed.size(), 2u);
  ExpectSameFrame(got_mixed[0], mixed[0], "classic on fd bus");
  ExpectSameFrame(got_mixed[1], mixed[1], "fd after classic");
}

TEST_P(BusConformance, BusOffIsReportedStopsSendingAndRecoveryRestoresTraffic) {
  std::array<CanFrame, 8> rx{};
  pair_->InjectBusOff();
  const IoResult off = pair_->a().Receive(rx);
  EXPECT_EQ(off.status, Status::kBusOff);
  for (std::size_t i = 0; i < off.count; ++i) EXPECT_EQ(rx[i].flags & hal::kCanFlagError, 0) << "no error frames as data";
  EXPECT_EQ(pair_->a().Counters().state, BusState::kBusOff);
  EXPECT_EQ(pair_->a().Counters().bus_off_events, 1u);
  const std::array<CanFrame, 1> one = {SeqFrame(1, 0x42)};
  const IoResult refused = pair_->a().Send(one);
  EXPECT_EQ(refused.status, Status::kBusOff);
  EXPECT_EQ(refused.count, 0u);
  EXPECT_EQ(pair_->a().Receive(rx).status, Status::kBusOff) << "bus-off persists until recovery";

  pair_->InjectRecovery();
  const IoResult back = pair_->a().Receive(rx);
  EXPECT_EQ(back.status, Status::kOk);
  EXPECT_EQ(back.count, 0u) << "the recovery report is not a data frame";
  EXPECT_EQ(pair_->a().Counters().state, BusState::kErrorActive);
  // The peer saw the same controller events; drain them, then traffic flows again.
  Drain(*pair_, pair_->b(), 0);
  EXPECT_EQ(pair_->b().Counters().state, BusState::kErrorActive);
  EXPECT_EQ(pair_->b().Counters().bus_off_events, 1u);
  const IoResult sent = pair_->a().Send(one);
  EXPECT_EQ(sent.status, Status::kOk);
  EXPECT_EQ(sent.count, 1u);
  pair_->Settle(pair_->b());
  const IoResult got = pair_->b().Receive(rx);
  EXPECT_EQ(got.status, Status::kOk);
  ASSERT_EQ(got.count, 1u);
  EXPECT_EQ(SeqOf(rx[0]), 1u);
  EXPECT_EQ(pair_->a().Counters().bus_off_events, 1u);
}

TEST_P(BusConformance, TimestampsLieWithinTheExchangeAndDoNotDecrease) {
  // Tolerance 1 ms: SocketCAN stamps in CLOCK_REALTIME, converted to CLOCK_MONOTONIC with the
  // offset read at Receive; a clock step between the two would show up as a shift.
  constexpr hal::TimeNs kTolNs = hal::kNsPerMs;
  const hal::TimeNs t0 = pair_->Now();
  std::array<CanFrame, 5> tx{};
  for (std::uint32_t i = 0; i < tx.size(); ++i) tx[i] = SeqFrame(i, 0x66);
  ASSERT_EQ(pair_->a().Send(tx).count, tx.size());
  pair_->Settle(pair_->b());
  const std::vector<CanFrame> got = Drain(*pair_, pair_->b(), tx.size());
  const hal::TimeNs t1 = pair_->Now();
  ASSERT_EQ(got.size(), tx.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_GE(got[i].timestamp_ns, t0 - kTolNs) << i;
    EXPECT_LE(got[i].timestamp_ns, t1 + kTolNs) << i;
    if (i > 0) {
      EXPECT_GE(got[i].timestamp_ns, got[i - 1].timestamp_ns) << i;
    }
  }
}

TEST_P(BusConformance, CountersFollowTheTraffic) {
  std::array<CanFrame, 7> tx{};
  for (std::uint32_t i = 0; i < tx.size(); ++i) tx[i] = SeqFrame(i, 0x70);
  ASSERT_EQ(pair_->a().Send(tx).count, 7u);
  ASSERT_EQ(pair_->a().Send(std::span<const CanFrame>(tx).first(3)).count, 3u);
  pair_->Settle(pair_->b());
  const std::vector<CanFrame> got = Drain(*pair_, pair_->b(), 10);
  ASSERT_EQ(got.size(), 10u);
  const hal::BusCounters a = pair_->a().Counters();
  const hal::BusCounters b = pair_->b().Counters();
  EXPECT_EQ(a.tx_frames, 10u);
  EXPECT_EQ(a.rx_frames, 0u);
  EXPECT_EQ(a.tx_refused, 0u);
  EXPECT_EQ(b.rx_frames, 10u);
  EXPECT_EQ(b.tx_frames, 0u);
  EXPECT_EQ(b.rx_overflow, 0u);
  EXPECT_EQ(b.bus_off_events, 0u);
  EXPECT_EQ(b.state, BusState::kErrorActive);
}

TEST_P(BusConformance, TheExchangeDoesNotAllocate) {
  if (!pair_->allocation_free()) GTEST_SKIP() << "the fake kernel allocates; the real ones are checked";
  std::array<CanFrame, 8> tx{};
  for (std::uint32_t i = 0; i < tx.size(); ++i) tx[i] = SeqFrame(i, 0x90);
  std::array<CanFrame, 16> rx{};
  std::size_t sent = 0;
  std::size_t received = 0;
  test_support::AllocationCounter counter;
  for (int round = 0; round < 1000; ++round) {
    sent += pair_->a().Send(tx).count;
    received += pair_->b().Receive(rx).count;
  }
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_EQ(sent, 8000u);
  EXPECT_GT(received, 0u);
}

INSTANTIATE_TEST_SUITE_P(Backends, BusConformance, ::testing::ValuesIn(AllBackends()),
                         [](const ::testing::TestParamInfo<BackendSpec>& p) { return p.param.name; });

}  // namespace
}  // namespace fw::conformance
