// emulator_test.cc: the bench emulator over the in-memory sim buses: replies and sensor frames
// per firmware cycle, and every scheduled fault at its cycle (silence, malformed burst, bus-off
// and restart); plans it cannot honour are refused.
#include "tools/vcan_bench/emulator.h"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>

#include "hal/sim/sim_can_network.h"

namespace fw::vcan_bench {
namespace {

constexpr const char* kConfigPath = "firmware/app/config/atlas_v5.conf";

class RecordingInjector final : public ErrorInjector {
 public:
  explicit RecordingInjector(hal::sim::SimCanNetwork* net) : net_(net) {}
  bool InjectBusOff(hal::BusId bus) override {
    last_off = bus;
    return net_->SetBusOff(bus, true) == Status::kOk;
  }
  bool InjectRestarted(hal::BusId bus) override {
    last_restart = bus;
    return net_->SetBusOff(bus, false) == Status::kOk;
  }
  int last_off = -1;
  int last_restart = -1;

 private:
  hal::sim::SimCanNetwork* net_;
};

class EmulatorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    app::ConfigError e;
    ASSERT_EQ(app::LoadRobotConfigFile(kConfigPath, &config_, &e), Status::kOk) << e.message.data();
    net_ = std::make_unique<hal::sim::SimCanNetwork>(config_.num_buses, nullptr);
    injector_ = std::make_unique<RecordingInjector>(net_.get());
    for (std::size_t b = 0; b < config_.num_buses; ++b) {
      devices_.push_back(net_->Port(static_cast<hal::BusId>(b), hal::sim::Side::kDevices));
    }
  }
  bool Init(const FaultPlan& plan, std::string* why) {
    return emu_.Init(config_, devices_, 1e-3, 175.0, plan, injector_.get(), why);
  }
  // One firmware cycle: exit-motor-mode to every actuator (they answer it), then service.
  void FirmwareCycle() {
    for (std::size_t b = 0; b < config_.num_buses; ++b) {
      std::vector<hal::CanFrame> cmds;
      for (std::size_t k = 0; k < config_.num_devices; ++k) {
        const auto& d = config_.devices[k];
        if (d.bus != b || d.kind != drivers::DeviceKind::kActuator) continue;
        hal::CanFrame f = drivers::FrameForBus(config_.buses[b], d.can_id, 8);
        const auto p = drivers::EncodeMitSpecial(drivers::MitFrameKind::kExitMotorMode, d.ranges);
        std::memcpy(f.data.data(), p.data(), 8);
        cmds.push_back(f);
      }
      net_->Port(static_cast<hal::BusId>(b), hal::sim::Side::kController)->Send(cmds);
    }
    emu_.Service();
  }
  std::vector<hal::CanFrame> Drain(std::size_t bus) {
    std::vector<hal::CanFrame> got(512);
    const hal::IoResult r = net_->Port(static_cast<hal::BusId>(bus), hal::sim::Side::kController)->Receive(got);
    got.resize(r.count);
    return got;
  }
  app::RobotConfig config_;
  std::unique_ptr<hal::sim::SimCanNetwork> net_;
  std::unique_ptr<RecordingInjector> injector_;
  std::vector<hal::CanBus*> devices_;
  Emulator emu_;
};

TEST_F(EmulatorTest, EveryActuatorRepliesAndSensorsStreamOncePerCycle) {
  std::string why;
  ASSERT_TRUE(Init(FaultPlan{}, &why)) << why;
  FirmwareCycle();
  EXPECT_EQ(emu_.cycle(), 0);
  FirmwareCycle();
  EXPECT_EQ(emu_.cycle(), 1);
  const std::vector<hal::CanFrame> bus0 = Drain(0);
  ASSERT_EQ(bus0.size(), 2u * 7u) << "6 replies and the left F/T frame, twice";
  EXPECT_EQ(bus0[0].id, 0u);
  EXPECT_EQ(bus0[0].data[0], 1) << "reply of actuator 1, first in command order";
  EXPECT_EQ(bus0[1].id, 0x20u) << "the sensor frame follows the cycle's first reply";
  EXPECT_EQ(Drain(4).size(), 2u * 5u) << "torso: 4 replies + IMU";
  EXPECT_EQ(emu_.bus_stats()[2].sensor_frames, 0u);
  EXPECT_EQ(emu_.bus_stats()[0].replies, 12u);
}

TEST_F(EmulatorTest, FaultsHappenAtTheirCycles) {
  FaultPlan plan;
  plan.silence_joint = "l_arm_elx";
  plan.silence_at = 3;
  plan.malformed_bus = 1;
  plan.malformed_at = 2;
  plan.bus_off_bus = 4;
  plan.bus_off_at = 4;
  plan.restart_after = 2;
  std::string why;
  ASSERT_TRUE(Init(plan, &why)) << why;
  for (int k = 0; k < 3; ++k) FirmwareCycle();  // cycles 0, 1, 2
  EXPECT_EQ(Drain(2).size(), 3u * 7u);
  const std::vector<hal::CanFrame> bus1 = Drain(1);
  const auto& s1 = emu_.bus_stats()[1];
  EXPECT_EQ(s1.malformed_passing, 5u) << "3 reply-id frames, 2 bad F/T frames";
  EXPECT_EQ(s1.malformed_unknown, 4u) << "0x555, 0x7EF (FD), an extended id, a remote request";
  EXPECT_EQ(bus1.size(), 3u * 7u + 9u);
  FirmwareCycle();  // cycle 3: l_arm_elx silent
  EXPECT_EQ(Drain(2).size(), 6u);
  EXPECT_EQ(injector_->last_off, -1);
  FirmwareCycle();  // cycle 4: bus-off on the torso bus
  EXPECT_EQ(injector_->last_off, 4);
  EXPECT_EQ(emu_.bus_stats()[4].bus_off_injected, 1u);
  FirmwareCycle();
  EXPECT_EQ(injector_->last_restart, -1);
  FirmwareCycle();  // cycle 6 = 4 + 2
  EXPECT_EQ(injector_->last_restart, 4);
  EXPECT_EQ(emu_.bus_stats()[4].restarted_injected, 1u);
}

TEST_F(EmulatorTest, PlansItCannotHonourAreRefused) {
  std::string why;
  FaultPlan plan;
  plan.silence_joint = "no_such_joint";
  plan.silence_at = 5;
  EXPECT_FALSE(Init(plan, &why));
  EXPECT_NE(why.find("no_such_joint"), std::string::npos);
  plan = FaultPlan{};
  plan.bus_off_bus = 0;
  EXPECT_FALSE(Init(plan, &why));
  EXPECT_NE(why.find("bus 0"), std::string::npos);
  plan.bus_off_bus = 7;
  EXPECT_FALSE(Init(plan, &why));
  Emulator other;
  plan = FaultPlan{};
  plan.bus_off_bus = 2;
  EXPECT_FALSE(other.Init(config_, devices_, 1e-3, 175.0, plan, nullptr, &why)) << "bus-off needs an injector";
}

}  // namespace
}  // namespace fw::vcan_bench
