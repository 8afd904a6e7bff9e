// wiring_test.cc: the default wiring is complete and valid, its bus load stays under 70 % at
// 1 kHz, and the load model agrees with the bus time the sim network measures for real traffic.
#include "drivers/wiring.h"

#include <gtest/gtest.h>

#include <array>

#include "drivers/bus_load.h"
#include "drivers/robot_io.h"
#include "hal/sim/sim_can_network.h"
#include "tests/drivers/test_devices.h"

namespace fw::drivers {
namespace {

TEST(Wiring, DefaultWiringIsValidAndComplete) {
  const Wiring& w = DefaultWiring();
  EXPECT_EQ(ValidateWiring(w), Status::kOk);
  int actuators = 0, imus = 0, fts = 0;
  for (const DeviceWiring& d : w.devices) {
    actuators += d.kind == DeviceKind::kActuator;
    imus += d.kind == DeviceKind::kImu;
    fts += d.kind == DeviceKind::kFootFt;
  }
  EXPECT_EQ(actuators, 30);
  EXPECT_EQ(imus, 1);
  EXPECT_EQ(fts, 2);
  EXPECT_GE(FindDevice(w, "r_leg_akx", DeviceKind::kActuator), 0);
  EXPECT_EQ(FindDevice(w, "r_leg_akx", DeviceKind::kImu), -1);
}

TEST(Wiring, ValidationCatchesDuplicatesAndBadIds) {
  const std::array<BusConfig, 1> buses = {{{"b", false, {1000000, 1000000}}}};
  std::array<DeviceWiring, 2> dev{};
  dev[0].name = "a";
  dev[0].can_id = 1;
  dev[1].name = "b";
  dev[1].can_id = 2;
  EXPECT_EQ(ValidateWiring(Wiring{buses, dev, 0}), Status::kOk);
  dev[1].can_id = 1;
  EXPECT_EQ(ValidateWiring(Wiring{buses, dev, 0}), Status::kInvalidInput) << "duplicate id";
  dev[1].can_id = 0;
  EXPECT_EQ(ValidateWiring(Wiring{buses, dev, 0}), Status::kInvalidInput) << "id = reply id";
  dev[1].can_id = 2;
  dev[1].bus = 1;
  EXPECT_EQ(ValidateWiring(Wiring{buses, dev, 0}), Status::kInvalidInput) << "missing bus";
  dev[1].bus = 0;
  dev[1].kind = DeviceKind::kImu;
  EXPECT_EQ(ValidateWiring(Wiring{buses, dev, 0}), Status::kInvalidInput)
      << "a 24-byte IMU frame does not fit a classic bus";
}

TEST(BusLoad, DefaultWiringStaysUnder70PercentAt1kHz) {
  std::array<BusLoad, hal::kMaxBuses> load{};
  ASSERT_EQ(ComputeBusLoad(DefaultWiring(), kDefaultCycleRate_Hz, &load), Status::kOk);
  for (std::size_t b = 0; b < DefaultWiring().buses.size(); ++b) {
    EXPECT_LT(load[b].load, 0.70) << DefaultWiring().buses[b].name;
    EXPECT_GT(load[b].load, 0.30) << "buses are used, not idle";
  }
  EXPECT_EQ(ComputeBusLoad(DefaultWiring(), 0.0, &load), Status::kInvalidInput);
}

TEST(BusLoad, ClassicCanCarriesAboutTwoActuatorsPerBusAt1kHz) {
  // 8-byte command (135 bits) + 6-byte reply (115 bits) at 1 Mbit/s = 250 us per actuator per
  // 1 ms cycle: two actuators load the bus to 50 %, three to 75 %.
  const std::array<BusConfig, 1> classic = {{{"c", false, {1000000, 1000000}}}};
  std::array<DeviceWiring, 3> dev{};
  for (std::size_t i = 0; i < dev.size(); ++i) dev[i].can_id = static_cast<std::uint16_t>(i + 1);
  std::array<BusLoad, hal::kMaxBuses> load{};
  ASSERT_EQ(ComputeBusLoad(Wiring{classic, std::span<const DeviceWiring>(dev.data(), 2), 0}, 1000.0, &load),
            Status::kOk);
  EXPECT_DOUBLE_EQ(load[0].load, 0.5);
  ASSERT_EQ(ComputeBusLoad(Wiring{classic, dev, 0}, 1000.0, &load), Status::kOk);
  EXPECT_DOUBLE_EQ(load[0].load, 0.75);
}

TEST(BusLoad, ModelMatchesTheBusTimeOfRealTraffic) {
  const Wiring& w = DefaultWiring();
  hal::sim::SimCanNetwork net(w.buses.size(), nullptr);
  std::array<hal::CanBus*, hal::kMaxBuses> ports{};
  for (std::size_t b = 0; b < w.buses.size(); ++b) {
    ASSERT_EQ(net.SetBitRates(static_cast<hal::BusId>(b), w.buses[b].rates), Status::kOk);
    ports[b] = net.Port(static_cast<hal::BusId>(b), hal::sim::Side::kController);
  }
  std::array<const char*, 30> joints{};
  std::size_t n = 0;
  for (const DeviceWiring& d : w.devices) {
    if (d.kind == DeviceKind::kActuator) joints[n++] = d.name;
  }
  RobotIo io;
  ASSERT_EQ(io.Init(w, std::span<hal::CanBus* const>(ports.data(), w.buses.size()), joints), Status::kOk);
  testing::FakeDevices devices(w, &net);
  hal::CommandFrame cmd;
  cmd.motors_enabled = true;
  cmd.num_joints = 30;
  hal::SensorFrame s;
  constexpr int kCycles = 50;
  for (int tick = 0; tick < kCycles; ++tick) {
    EXPECT_EQ(io.Receive(tick, &s), fw::Status::kOk);
    EXPECT_EQ(io.Send(cmd), fw::Status::kOk);
    devices.Cycle();
  }
  std::array<BusLoad, hal::kMaxBuses> load{};
  ASSERT_EQ(ComputeBusLoad(w, 1000.0, &load), Status::kOk);
  for (std::size_t b = 0; b < w.buses.size(); ++b) {
    EXPECT_EQ(net.busy_ns(static_cast<hal::BusId>(b)), kCycles * load[b].busy_ns_per_cycle) << w.buses[b].name;
  }
}

}  // namespace
}  // namespace fw::drivers
