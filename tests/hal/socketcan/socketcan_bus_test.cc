// socketcan_bus_test.cc: the SocketCAN back end's own behaviour over the in-memory fake kernel:
// open errors, filters, a full transmit queue, a link that goes down or vanishes and comes back,
// error states, malformed frames, timestamps, waiting with a deadline.
#include "hal/socketcan/socketcan_bus.h"

#include <errno.h>
#include <gtest/gtest.h>
#include <linux/can/error.h>

#include <array>
#include <cstring>

#include "hal/socketcan/bus_waiter.h"
#include "tests/hal/socketcan/fake_can_kernel.h"

namespace fw::hal::socketcan {
namespace {

using test_support::FakeCanKernel;

CanFrame Frame(std::uint32_t id, std::uint8_t len = 8, std::uint8_t flags = 0) {
  CanFrame f;
  f.id = id;
  f.len = len;
  f.flags = flags;
  for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(id + i);
  return f;
}

canfd_frame Wire(canid_t id, std::uint8_t len, std::uint8_t d1 = 0) {
  canfd_frame w;
  std::memset(&w, 0, sizeof(w));
  w.can_id = id;
  w.len = len;
  w.data[1] = d1;
  return w;
}

class SocketCanBusTest : public ::testing::Test {
 protected:
  void SetUp() override {
    kernel().Reset();
    kernel().AddInterface("can0", CANFD_MTU);
    kernel().AddInterface("can1", CAN_MTU);
  }
  static FakeCanKernel& kernel() { return FakeCanKernel::Instance(); }
  static const SocketApi& api() { return FakeCanKernel::Api(); }
  static SocketCanOptions Opts(const char* name, bool fd = false) {
    SocketCanOptions o;
    o.ifname = name;
    o.fd = fd;
    return o;
  }
  std::array<CanFrame, 32> rx_{};
};

TEST_F(SocketCanBusTest, OpenRejectsBadNamesAndFiltersAndReportsMissingInterfaces) {
  SocketCanBus bus(api());
  EXPECT_EQ(bus.Open(Opts("")), Status::kInvalidInput);
  EXPECT_EQ(bus.Open(Opts("a_name_too_long_x")), Status::kInvalidInput) << "16 chars > IFNAMSIZ-1";
  const IdFilter bad[] = {{0x800, 0x7FF, false}};
  SocketCanOptions o = Opts("can0");
  o.filters = bad;
  EXPECT_EQ(bus.Open(o), Status::kInvalidInput) << "0x800 does not fit 11 bits";
  EXPECT_FALSE(bus.configured());
  std::array<IdFilter, kMaxFilters + 1> many{};
  o.filters = many;
  EXPECT_EQ(bus.Open(o), Status::kInvalidInput);

  EXPECT_EQ(bus.Open(Opts("can7")), Status::kUnavailable);
  EXPECT_TRUE(bus.configured()) << "a missing interface is retried later";
  EXPECT_EQ(bus.stats().last_errno, ENODEV);
  EXPECT_EQ(bus.Open(Opts("can1", true)), Status::kUnavailable) << "FD required on a classic interface";
  EXPECT_FALSE(bus.configured()) << "a wiring error is not retried";
  EXPECT_EQ(bus.Send(std::span<const CanFrame>()).status, Status::kUnavailable);
  EXPECT_EQ(kernel().open_sockets(), 0) << "failed opens leave no socket behind";
}

TEST_F(SocketCanBusTest, FdIsEnabledWhereTheInterfaceCarriesIt) {
  SocketCanBus fd_bus(api());
  SocketCanBus classic_bus(api());
  ASSERT_EQ(fd_bus.Open(Opts("can0")), Status::kOk);
  ASSERT_EQ(classic_bus.Open(Opts("can1")), Status::kOk);
  EXPECT_TRUE(fd_bus.fd_enabled());
  EXPECT_FALSE(classic_bus.fd_enabled());
  const std::array<CanFrame, 2> frames = {Frame(1), Frame(2, 16, kCanFlagFd)};
  EXPECT_EQ(fd_bus.Send(frames).count, 2u);
  const IoResult r = classic_bus.Send(frames);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_EQ(r.count, 1u);
}

TEST_F(SocketCanBusTest, FiltersPassOnlyTheListedIdsInTheirFormat) {
  SocketCanBus tx(api());
  SocketCanBus rx(api());
  const IdFilter filters[] = {{0x000, 0x7FF, false}, {0x120, 0x7F0, false}, {0x1000, kCanExtIdMask, true}};
  SocketCanOptions o = Opts("can0");
  o.filters = filters;
  ASSERT_EQ(tx.Open(Opts("can0")), Status::kOk);
  ASSERT_EQ(rx.Open(o), Status::kOk);
  const std::array<CanFrame, 6> frames = {
      Frame(0x000),                     // pass: exact
      Frame(0x001),                     // no
      Frame(0x12F),                     // pass: 0x120/0x7F0 range
      Frame(0x130),                     // no
      Frame(0x000, 8, kCanFlagExtended),  // no: extended id 0 is not standard id 0
      Frame(0x1000, 8, kCanFlagExtended),  // pass
  };
  const IoResult sent = tx.Send(frames);
  EXPECT_EQ(sent.count, 6u);
  const IoResult got = rx.Receive(rx_);
  ASSERT_EQ(got.count, 3u);
  EXPECT_EQ(rx_[0].id, 0x000u);
  EXPECT_EQ(rx_[1].id, 0x12Fu);
  EXPECT_EQ(rx_[2].id, 0x1000u);
  EXPECT_TRUE(rx_[2].extended());
}

TEST_F(SocketCanBusTest, AFullTransmitQueueIsCountedAndNeverWaitedFor) {
  SocketCanBus tx(api());
  SocketCanBus rx(api());
  ASSERT_EQ(tx.Open(Opts("can0")), Status::kOk);
  ASSERT_EQ(rx.Open(Opts("can0")), Status::kOk);
  std::array<CanFrame, 40> frames{};
  for (std::uint32_t i = 0; i < frames.size(); ++i) frames[i] = Frame(i);
  for (int err : {ENOBUFS, EAGAIN}) {
    kernel().RefuseSendsAfter(35, err);  // the queue fills inside the second sendmmsg chunk
    const BusCounters before = tx.Counters();
    const IoResult r = tx.Send(frames);
    EXPECT_EQ(r.status, Status::kWouldBlock);
    EXPECT_EQ(r.count, 35u);
    EXPECT_EQ(tx.Counters().tx_refused - before.tx_refused, 5u);
    EXPECT_EQ(tx.Counters().tx_frames - before.tx_frames, 35u);
    EXPECT_EQ(tx.stats().last_errno, err);
    kernel().ClearSendRefusal();
    std::array<CanFrame, 64> all{};
    EXPECT_EQ(rx.Receive(all).count, 35u) << "the refused frames were dropped, not queued";
  }
  EXPECT_EQ(tx.stats().would_block_calls, 2u);
  EXPECT_EQ(tx.Send(frames).status, Status::kOk) << "the next tick sends normally";
}

TEST_F(SocketCanBusTest, AnInterfaceThatGoesDownIsUnavailableUntilItIsUpAgain) {
  SocketCanBus a(api());
  SocketCanBus b(api());
  ASSERT_EQ(a.Open(Opts("can0")), Status::kOk);
  ASSERT_EQ(b.Open(Opts("can0")), Status::kOk);
  kernel().SetInterfaceUp("can0", false);
  const std::array<CanFrame, 1> one = {Frame(5)};
  EXPECT_EQ(b.Receive(rx_).status, Status::kUnavailable) << "ENETDOWN on the socket";
  EXPECT_EQ(b.Receive(rx_).status, Status::kUnavailable) << "still down: nothing received since";
  EXPECT_EQ(a.Send(one).status, Status::kUnavailable);
  EXPECT_EQ(a.stats().link_down_events, 1u);
  EXPECT_GE(a.socket_fd(), 0) << "the socket is kept: the interface still exists";
  kernel().SetInterfaceUp("can0", true);
  EXPECT_EQ(a.Send(one).status, Status::kOk);
  const IoResult r = b.Receive(rx_);
  EXPECT_EQ(r.status, Status::kOk);
  EXPECT_EQ(r.count, 1u);
}

TEST_F(SocketCanBusTest, AVanishedInterfaceIsReportedAndReopenedWhenItComesBack) {
  SocketCanBus bus(api());
  SocketCanOptions o = Opts("can0");
  o.reopen_interval_calls = 10;
  const IdFilter only_7[] = {{0x7, 0x7FF, false}};
  o.filters = only_7;
  ASSERT_EQ(bus.Open(o), Status::kOk);
  const int first_index = bus.ifindex();
  kernel().RemoveInterface("can0");
  EXPECT_EQ(bus.Receive(rx_).status, Status::kUnavailable) << "ENODEV";
  EXPECT_EQ(bus.socket_fd(), -1) << "the socket of a vanished interface is closed";
  EXPECT_EQ(bus.stats().vanished_events, 1u);
  for (int i = 0; i < 25; ++i) EXPECT_EQ(bus.Receive(rx_).status, Status::kUnavailable);
  EXPECT_EQ(bus.stats().reopen_attempts, 2u) << "one attempt per 10 calls";
  EXPECT_EQ(bus.stats().reopens, 0u);

  kernel().AddInterface("can0", CANFD_MTU);  // back, with a new index
  int calls = 0;
  while (bus.socket_fd() < 0 && calls < 20) {
    bus.Receive(rx_);
    ++calls;
  }
  ASSERT_GE(bus.socket_fd(), 0);
  EXPECT_LE(calls, 10);
  EXPECT_EQ(bus.stats().reopens, 1u);
  EXPECT_NE(bus.ifindex(), first_index);
  // Options survive the reopen: the filter still applies.
  SocketCanBus peer(api());
  ASSERT_EQ(peer.Open(Opts("can0")), Status::kOk);
  const std::array<CanFrame, 2> two = {Frame(0x6), Frame(0x7)};
  EXPECT_EQ(peer.Send(two).count, 2u);
  const IoResult r = bus.Receive(rx_);
  ASSERT_EQ(r.count, 1u);
  EXPECT_EQ(rx_[0].id, 0x7u);
}

TEST_F(SocketCanBusTest, SendingOnAVanishedInterfaceReportsItToo) {
  SocketCanBus bus(api());
  ASSERT_EQ(bus.Open(Opts("can0")), Status::kOk);
  kernel().RemoveInterface("can0");
  const std::array<CanFrame, 1> one = {Frame(1)};
  // The socket was unbound by the removal: sending fails with ENXIO.
  EXPECT_EQ(bus.Send(one).status, Status::kUnavailable);
  EXPECT_EQ(bus.stats().vanished_events, 1u);
  EXPECT_EQ(bus.socket_fd(), -1);
}

TEST_F(SocketCanBusTest, ErrorFramesDriveTheStateAndAreCountedByClassButNeverReturned) {
  SocketCanBus bus(api());
  ASSERT_EQ(bus.Open(Opts("can0")), Status::kOk);
  kernel().Inject("can0", Wire(0x20, 2), CAN_MTU);
  kernel().Inject("can0", Wire(CAN_ERR_FLAG | CAN_ERR_CRTL, 8, CAN_ERR_CRTL_RX_WARNING), CAN_MTU);
  kernel().Inject("can0", Wire(0x21, 2), CAN_MTU);
  IoResult r = bus.Receive(rx_);
  EXPECT_EQ(r.status, Status::kOk);
  ASSERT_EQ(r.count, 2u) << "data frames only";
  EXPECT_EQ(rx_[0].id, 0x20u);
  EXPECT_EQ(rx_[1].id, 0x21u);
  EXPECT_EQ(bus.Counters().state, BusState::kErrorWarning);

  kernel().Inject("can0", Wire(CAN_ERR_FLAG | CAN_ERR_CRTL, 8, CAN_ERR_CRTL_TX_PASSIVE), CAN_MTU);
  kernel().Inject("can0", Wire(CAN_ERR_FLAG | CAN_ERR_ACK, 8), CAN_MTU);
  bus.Receive(rx_);
  EXPECT_EQ(bus.Counters().state, BusState::kErrorPassive);
  kernel().Inject("can0", Wire(CAN_ERR_FLAG | CAN_ERR_BUSOFF, 8), CAN_MTU);
  kernel().Inject("can0", Wire(0x22, 1), CAN_MTU);
  r = bus.Receive(rx_);
  EXPECT_EQ(r.status, Status::kBusOff);
  EXPECT_EQ(r.count, 1u) << "frames read in the same call are still returned";
  kernel().Inject("can0", Wire(CAN_ERR_FLAG | CAN_ERR_RESTARTED, 8), CAN_MTU);
  EXPECT_EQ(bus.Receive(rx_).status, Status::kOk);
  EXPECT_EQ(bus.Counters().state, BusState::kErrorActive);

  const SocketCanStats& s = bus.stats();
  EXPECT_EQ(bus.Counters().error_frames, 5u);
  EXPECT_EQ(bus.Counters().bus_off_events, 1u);
  EXPECT_EQ(s.errors.warning, 1u);
  EXPECT_EQ(s.errors.passive, 1u);
  EXPECT_EQ(s.errors.no_ack, 1u);
  EXPECT_EQ(s.errors.bus_off, 1u);
  EXPECT_EQ(s.errors.restarted, 1u);
  EXPECT_EQ(bus.Counters().rx_frames, 3u);
}

TEST_F(SocketCanBusTest, AnErrorMaskOfZeroIgnoresErrorFrames) {
  SocketCanBus bus(api());
  SocketCanOptions o = Opts("can0");
  o.error_mask = 0;
  ASSERT_EQ(bus.Open(o), Status::kOk);
  kernel().Inject("can0", Wire(CAN_ERR_FLAG | CAN_ERR_BUSOFF, 8), CAN_MTU);
  EXPECT_EQ(bus.Receive(rx_).status, Status::kOk);
  EXPECT_EQ(bus.Counters().state, BusState::kErrorActive);
  EXPECT_EQ(bus.Counters().error_frames, 0u);
}

TEST_F(SocketCanBusTest, MalformedFramesAreCountedAndDropped) {
  SocketCanBus bus(api());
  ASSERT_EQ(bus.Open(Opts("can0")), Status::kOk);
  kernel().Inject("can0", Wire(0x30, 9), CAN_MTU);     // classic len 9
  kernel().Inject("can0", Wire(0x31, 13), CANFD_MTU);  // FD len 13
  kernel().Inject("can0", Wire(0x32, 1), CAN_MTU);
  const IoResult r = bus.Receive(rx_);
  ASSERT_EQ(r.count, 1u);
  EXPECT_EQ(rx_[0].id, 0x32u);
  EXPECT_EQ(bus.stats().malformed_frames, 2u);
}

TEST_F(SocketCanBusTest, TimestampsAreTheKernelReceiveTimeOnTheMonotonicClock) {
  SocketCanBus a(api());
  SocketCanBus b(api());
  ASSERT_EQ(a.Open(Opts("can0")), Status::kOk);
  ASSERT_EQ(b.Open(Opts("can0")), Status::kOk);
  const std::array<CanFrame, 1> one = {Frame(1)};
  const TimeNs t_send = kernel().mono_ns();
  a.Send(one);
  kernel().Advance(3 * kNsPerMs);  // received 3 ms after it arrived
  ASSERT_EQ(b.Receive(rx_).count, 1u);
  EXPECT_EQ(rx_[0].timestamp_ns, t_send) << "arrival time, not read time (exact on the fake clock)";
}

TEST_F(SocketCanBusTest, ReceiveBoundsTheWorkPerCallUnderAnErrorFrameFlood) {
  SocketCanBus bus(api());
  ASSERT_EQ(bus.Open(Opts("can0")), Status::kOk);
  kernel().SetRxCapacity(2000);
  SocketCanBus flooded(api());
  ASSERT_EQ(flooded.Open(Opts("can0")), Status::kOk);
  for (int i = 0; i < 1000; ++i) kernel().Inject("can0", Wire(CAN_ERR_FLAG | CAN_ERR_BUSERROR, 8), CAN_MTU);
  flooded.Receive(rx_);
  EXPECT_EQ(flooded.Counters().error_frames, kMaxReceiveRounds * kSocketBatch);
}

TEST_F(SocketCanBusTest, WaitReadableReturnsAtOnceWhenFramesArePendingElseAtTheDeadline) {
  SocketCanBus a(api());
  SocketCanBus b(api());
  SocketCanBus c(api());
  ASSERT_EQ(a.Open(Opts("can0")), Status::kOk);
  ASSERT_EQ(b.Open(Opts("can0")), Status::kOk);
  ASSERT_EQ(c.Open(Opts("can1")), Status::kOk);
  const SocketCanBus* buses[] = {&b, &c};
  std::uint32_t mask = 99;
  const TimeNs t0 = MonotonicNowNs(api());
  ASSERT_EQ(WaitReadable(buses, t0 + 5 * kNsPerMs, &mask, api()), Status::kOk);
  EXPECT_EQ(mask, 0u);
  EXPECT_EQ(MonotonicNowNs(api()), t0 + 5 * kNsPerMs) << "the fake kernel sleeps to the deadline";
  const std::array<CanFrame, 1> one = {Frame(1)};
  a.Send(one);
  const TimeNs t1 = MonotonicNowNs(api());
  ASSERT_EQ(WaitReadable(buses, t1 + 5 * kNsPerMs, &mask, api()), Status::kOk);
  EXPECT_EQ(mask, 1u) << "bus index 0 (b) is readable";
  EXPECT_EQ(MonotonicNowNs(api()), t1);
  ASSERT_EQ(WaitReadable(buses, t1 - kNsPerMs, &mask, api()), Status::kOk) << "past deadline";
  EXPECT_EQ(mask, 1u);
  EXPECT_EQ(WaitReadable(buses, t1, nullptr, api()), Status::kInvalidInput);
}

}  // namespace
}  // namespace fw::hal::socketcan
