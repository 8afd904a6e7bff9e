// staging_bus_test.cc: the receive stage in front of a bus: completion by actuator id and sensor
// frames, order and statuses kept for the drivers, send pass-through.
#include "firmware/app/staging_bus.h"

#include <gtest/gtest.h>

#include <array>

#include "hal/sim/sim_can_network.h"

namespace fw::app {
namespace {

hal::CanFrame Reply(std::uint8_t actuator) {
  hal::CanFrame f;
  f.id = 0;
  f.len = 6;
  f.data[0] = actuator;
  return f;
}
hal::CanFrame Sensor(std::uint16_t id) {
  hal::CanFrame f;
  f.id = id;
  f.len = 16;
  f.flags = hal::kCanFlagFd;
  return f;
}

class StagingBusTest : public ::testing::Test {
 protected:
  void SetUp() override {
    stage_.Attach(net_.Port(0, hal::sim::Side::kController));
    ReplyExpectation e;
    e.ExpectActuator(1);
    e.ExpectActuator(2);
    e.num_sensor_ids = 1;
    e.sensor_ids[0] = 0x20;
    stage_.set_expectation(e);
  }
  void DeviceSends(std::initializer_list<hal::CanFrame> frames) {
    const std::vector<hal::CanFrame> v(frames);
    ASSERT_EQ(devices()->Send(v).count, v.size());
  }
  hal::sim::SimCanPort* devices() { return net_.Port(0, hal::sim::Side::kDevices); }
  hal::sim::SimCanNetwork net_{1, nullptr};
  StagingBus stage_;
};

TEST_F(StagingBusTest, CompleteOnlyWhenEveryExpectedActuatorAndSensorIsIn) {
  EXPECT_FALSE(stage_.Complete());
  DeviceSends({Reply(1), Reply(1), Reply(200)});  // a repeat and a stranger do not count
  stage_.Pull();
  EXPECT_FALSE(stage_.Complete());
  EXPECT_EQ(stage_.replies_seen(), 1u);
  DeviceSends({Reply(2)});
  stage_.Pull();
  EXPECT_FALSE(stage_.Complete()) << "the F/T frame is still missing";
  DeviceSends({Sensor(0x20)});
  stage_.Pull();
  EXPECT_TRUE(stage_.Complete());
  std::array<hal::CanFrame, 8> rx{};
  const hal::IoResult r = stage_.Receive(rx);
  ASSERT_EQ(r.count, 5u);
  EXPECT_EQ(rx[0].data[0], 1);
  EXPECT_EQ(rx[2].data[0], 200);
  EXPECT_EQ(rx[4].id, 0x20u) << "handed out in arrival order";
  EXPECT_FALSE(stage_.Complete()) << "Receive starts the next cycle's count";
}

TEST_F(StagingBusTest, NothingExpectedIsCompleteAtOnce) {
  stage_.set_expectation(ReplyExpectation{});
  EXPECT_TRUE(stage_.Complete());
}

TEST_F(StagingBusTest, FramesLeftByASmallSpanStillCount) {
  DeviceSends({Reply(1), Reply(2), Sensor(0x20)});
  std::array<hal::CanFrame, 1> one{};
  EXPECT_EQ(stage_.Receive(one).count, 1u);
  EXPECT_TRUE(stage_.Complete() == false);
  EXPECT_EQ(stage_.replies_seen(), 1u) << "actuator 2's reply is still staged";
  std::array<hal::CanFrame, 4> rest{};
  EXPECT_EQ(stage_.Receive(rest).count, 2u);
}

TEST_F(StagingBusTest, TheInnerBusStatusReachesTheNextReceive) {
  // Overflow the sim's receive queue (256 frames) before the stage pulls.
  std::array<hal::CanFrame, 300> many{};
  for (auto& f : many) f = Reply(1);
  for (std::size_t i = 0; i < many.size(); ++i) devices()->Send(std::span<const hal::CanFrame>(&many[i], 1));
  stage_.Pull();  // the status is kept, not lost in the pull
  std::array<hal::CanFrame, 512> rx{};
  const hal::IoResult r = stage_.Receive(rx);
  EXPECT_EQ(r.status, Status::kOverflow);
  EXPECT_EQ(r.count, StagingBus::kCapacity);
  EXPECT_EQ(stage_.Counters().rx_overflow, 300u - 256u);
  EXPECT_EQ(net_.SetBusOff(0, true), fw::Status::kOk);
  EXPECT_EQ(stage_.Receive(rx).status, Status::kBusOff);
  EXPECT_EQ(stage_.Counters().state, hal::BusState::kBusOff);
  EXPECT_EQ(stage_.Send(std::span<const hal::CanFrame>(many.data(), 1)).status, Status::kBusOff);
}

TEST_F(StagingBusTest, SendPassesStraightThrough) {
  const std::array<hal::CanFrame, 2> cmds = {Sensor(1), Sensor(2)};
  EXPECT_EQ(stage_.Send(cmds).count, 2u);
  std::array<hal::CanFrame, 4> rx{};
  EXPECT_EQ(devices()->Receive(rx).count, 2u);
  StagingBus unattached;
  EXPECT_EQ(unattached.Send(cmds).status, Status::kUnavailable);
  EXPECT_EQ(unattached.Receive(rx).status, Status::kUnavailable);
}

}  // namespace
}  // namespace fw::app
