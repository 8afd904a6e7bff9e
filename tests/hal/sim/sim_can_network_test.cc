// sim_can_network_test.cc: the in-memory multi-bus exchange, its counters, faults and clock.
#include "hal/sim/sim_can_network.h"

#include <gtest/gtest.h>

#include <array>

#include "hal/sim/stepped_clock.h"
#include "tests/support/alloc_counter.h"

namespace fw::hal::sim {
namespace {

CanFrame MakeFrame(std::uint32_t id, std::uint8_t len, std::uint8_t fill) {
  CanFrame f;
  f.id = id;
  f.len = len;
  for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(fill + i);
  return f;
}

TEST(SimCanNetwork, FramesCrossFromControllerToDevicesInOrderOnTheirOwnBus) {
  SteppedClock clock(5 * kNsPerMs);
  SimCanNetwork net(3, &clock);
  std::array<CanFrame, 3> tx = {MakeFrame(1, 8, 10), MakeFrame(2, 8, 20), MakeFrame(3, 2, 30)};
  const IoResult sent = net.Port(1, Side::kController)->Send(tx);
  EXPECT_EQ(sent.status, Status::kOk);
  EXPECT_EQ(sent.count, 3u);

  std::array<CanFrame, 8> rx{};
  // Nothing on the other buses, nothing echoed back to the sender.
  EXPECT_EQ(net.Port(0, Side::kDevices)->Receive(rx).count, 0u);
  EXPECT_EQ(net.Port(2, Side::kDevices)->Receive(rx).count, 0u);
  EXPECT_EQ(net.Port(1, Side::kController)->Receive(rx).count, 0u);

  const IoResult got = net.Port(1, Side::kDevices)->Receive(rx);
  ASSERT_EQ(got.status, Status::kOk);
  ASSERT_EQ(got.count, 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(rx[i].id, tx[i].id);
    EXPECT_EQ(rx[i].len, tx[i].len);
    EXPECT_EQ(rx[i].data, tx[i].data);
    EXPECT_EQ(rx[i].timestamp_ns, 5 * kNsPerMs) << "stamped with the clock at send time";
  }
  EXPECT_EQ(net.Port(1, Side::kController)->Counters().tx_frames, 3u);
  EXPECT_EQ(net.Port(1, Side::kDevices)->Counters().rx_frames, 3u);

  // And back the other way.
  std::array<CanFrame, 1> reply = {MakeFrame(0, 6, 7)};
  EXPECT_EQ(net.Port(1, Side::kDevices)->Send(reply).count, 1u);
  const IoResult back = net.Port(1, Side::kController)->Receive(rx);
  EXPECT_EQ(back.count, 1u);
  EXPECT_EQ(rx[0].data[5], 12);
}

TEST(SimCanNetwork, ReceiveReturnsAtMostTheSpanAndKeepsTheRest) {
  SimCanNetwork net(1, nullptr);
  std::array<CanFrame, 5> tx{};
  for (std::size_t i = 0; i < tx.size(); ++i) tx[i] = MakeFrame(static_cast<std::uint32_t>(i), 1, 0);
  net.Port(0, Side::kController)->Send(tx);
  std::array<CanFrame, 2> rx{};
  EXPECT_EQ(net.Port(0, Side::kDevices)->Receive(rx).count, 2u);
  EXPECT_EQ(rx[1].id, 1u);
  EXPECT_EQ(net.Port(0, Side::kDevices)->Receive(rx).count, 2u);
  EXPECT_EQ(rx[0].id, 2u);
  EXPECT_EQ(net.Port(0, Side::kDevices)->Receive(rx).count, 1u);
  EXPECT_EQ(rx[0].id, 4u);
}

TEST(SimCanNetwork, InvalidFrameStopsTheBatch) {
  SimCanNetwork net(1, nullptr);
  std::array<CanFrame, 3> tx = {MakeFrame(1, 8, 0), MakeFrame(2, 8, 0), MakeFrame(3, 8, 0)};
  tx[1].len = 9;  // classic frames carry at most 8 bytes
  const IoResult r = net.Port(0, Side::kController)->Send(tx);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_EQ(r.count, 1u);
}

TEST(SimCanNetwork, FullReceiveQueueLosesFramesAndReportsOverflowOnce) {
  SimCanNetwork net(1, nullptr);
  const std::array<CanFrame, 1> one = {MakeFrame(1, 0, 0)};
  for (std::size_t i = 0; i < kSimQueueCapacity + 3; ++i) net.Port(0, Side::kController)->Send(one);
  std::array<CanFrame, kSimQueueCapacity + 8> rx{};
  const IoResult r = net.Port(0, Side::kDevices)->Receive(rx);
  EXPECT_EQ(r.status, Status::kOverflow);
  EXPECT_EQ(r.count, kSimQueueCapacity);
  EXPECT_EQ(net.Port(0, Side::kDevices)->Counters().rx_overflow, 3u);
  EXPECT_EQ(net.Port(0, Side::kDevices)->Receive(rx).status, Status::kOk);
}

TEST(SimCanNetwork, BusOffStopsTrafficUntilCleared) {
  SimCanNetwork net(2, nullptr);
  const std::array<CanFrame, 1> one = {MakeFrame(1, 1, 0)};
  net.Port(0, Side::kController)->Send(one);
  ASSERT_EQ(net.SetBusOff(0, true), Status::kOk);
  EXPECT_EQ(net.Port(0, Side::kController)->Send(one).status, Status::kBusOff);
  std::array<CanFrame, 4> rx{};
  EXPECT_EQ(net.Port(0, Side::kDevices)->Receive(rx).status, Status::kBusOff);
  EXPECT_EQ(net.Port(0, Side::kDevices)->Counters().state, BusState::kBusOff);
  EXPECT_EQ(net.Port(1, Side::kController)->Send(one).status, Status::kOk) << "other bus unaffected";
  EXPECT_EQ(net.SetBusOff(0, false), fw::Status::kOk);
  EXPECT_EQ(net.Port(0, Side::kDevices)->Receive(rx).count, 0u) << "frames in flight were lost";
  EXPECT_EQ(net.Port(0, Side::kController)->Send(one).status, Status::kOk);
  EXPECT_EQ(net.Port(0, Side::kDevices)->Receive(rx).count, 1u);
  EXPECT_EQ(net.Port(0, Side::kDevices)->Counters().bus_off_events, 1u);
}

TEST(SimCanNetwork, DropRuleLosesOnlyTheNamedFrames) {
  SimCanNetwork net(1, nullptr);
  EXPECT_EQ(net.DropNext(0, Side::kDevices, 0x7, 2), fw::Status::kOk);
  const std::array<CanFrame, 2> pair = {MakeFrame(0x7, 1, 0), MakeFrame(0x8, 1, 0)};
  std::array<CanFrame, 4> rx{};
  for (int tick = 0; tick < 3; ++tick) {
    net.Port(0, Side::kDevices)->Send(pair);
    const IoResult r = net.Port(0, Side::kController)->Receive(rx);
    if (tick < 2) {
      ASSERT_EQ(r.count, 1u);
      EXPECT_EQ(rx[0].id, 0x8u);
    } else {
      EXPECT_EQ(r.count, 2u);
    }
  }
}

TEST(SimCanNetwork, BusTimeAccumulatesWorstCaseFrameTime) {
  SimCanNetwork net(1, nullptr);
  ASSERT_EQ(net.SetBitRates(0, BusBitRates{1000000, 1000000}), Status::kOk);
  const std::array<CanFrame, 2> two = {MakeFrame(1, 8, 0), MakeFrame(2, 6, 0)};
  net.Port(0, Side::kController)->Send(two);
  EXPECT_EQ(net.busy_ns(0), (135 + 115) * 1000) << "8-byte + 6-byte classic frames at 1 Mbit/s";
  net.ResetLoad();
  EXPECT_EQ(net.busy_ns(0), 0);
  EXPECT_EQ(net.SetBitRates(0, BusBitRates{0, 1}), Status::kInvalidInput);
}

TEST(SimCanNetwork, ExchangeDoesNotAllocate) {
  SimCanNetwork net(2, nullptr);
  std::array<CanFrame, 8> tx{};
  std::array<CanFrame, 8> rx{};
  test_support::AllocationCounter counter;
  for (int i = 0; i < 1000; ++i) {
    net.Port(i % 2, Side::kController)->Send(tx);
    net.Port(i % 2, Side::kDevices)->Receive(rx);
  }
  EXPECT_EQ(counter.allocations(), 0);
}

TEST(SteppedClock, MovesOnlyForwardAndSleepJumpsToTheDeadline) {
  SteppedClock clock;
  EXPECT_EQ(clock.Now(), 0);
  clock.Advance(kNsPerMs);
  EXPECT_EQ(clock.Now(), kNsPerMs);
  clock.Advance(-5);
  EXPECT_EQ(clock.Now(), kNsPerMs);
  EXPECT_EQ(clock.SleepUntil(3 * kNsPerMs), Status::kOk);
  EXPECT_EQ(clock.Now(), 3 * kNsPerMs);
  EXPECT_EQ(clock.SleepUntil(kNsPerMs), fw::Status::kOk);
  EXPECT_EQ(clock.Now(), 3 * kNsPerMs);
  Clock& as_interface = clock;
  EXPECT_EQ(as_interface.Now(), 3 * kNsPerMs);
}

}  // namespace
}  // namespace fw::hal::sim
