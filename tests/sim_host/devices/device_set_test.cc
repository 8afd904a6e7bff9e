// device_set_test.cc: the device set on the default wiring over the in-memory buses: frames
// routed by bus and id, replies then sensor frames per bus, set-up errors, run-time faults by
// name, and a tick without heap allocation.
#include "sim_host/devices/device_set.h"

#include <gtest/gtest.h>

#include <deque>

#include "hal/sim/sim_can_network.h"
#include "sim_host/devices/still_plants.h"
#include "tests/sim_host/devices/test_plants.h"
#include "tests/support/alloc_counter.h"

namespace fw::sim::devices {
namespace {

// Every device of the default wiring over still plants, on a sim network.
struct Rig {
  Rig()
      : wiring(drivers::DefaultWiring()),
        net(wiring.buses.size(), nullptr),
        set(wiring.buses.size()) {
    for (std::size_t b = 0; b < wiring.buses.size(); ++b) {
      device_ports.push_back(net.Port(static_cast<hal::BusId>(b), hal::sim::Side::kDevices));
    }
    SoleWrench w;
    w.force_N = Vec3(0, 0, 800);
    for (const drivers::DeviceWiring& d : wiring.devices) {
      std::string why;
      if (d.kind == drivers::DeviceKind::kActuator) {
        MitActuatorConfig c;
        c.wiring = d;
        c.bus = wiring.buses[d.bus];
        c.reply_id = wiring.reply_id;
        c.effort_limit_Nm = d.ranges.tau_max_Nm;
        joints.emplace_back(0.1);
        why = set.AddActuator(c, &joints.back());
      } else if (d.kind == drivers::DeviceKind::kImu) {
        SensorConfig c;
        c.wiring = d;
        c.bus = wiring.buses[d.bus];
        why = set.AddImu(c, &imu);
      } else {
        SensorConfig c;
        c.wiring = d;
        c.bus = wiring.buses[d.bus];
        loads.emplace_back(w);
        why = set.AddFootFt(c, &loads.back());
      }
      EXPECT_EQ(why, "") << d.name;
    }
  }
  std::span<hal::CanBus* const> ports() const { return device_ports; }
  // Sends an enter-motor-mode frame from the controller side to every actuator.
  void CommandAll() {
    for (const drivers::DeviceWiring& d : wiring.devices) {
      if (d.kind != drivers::DeviceKind::kActuator) continue;
      const hal::CanFrame f =
          testing::SpecialFrame(d.can_id, drivers::MitFrameKind::kEnterMotorMode, d.ranges);
      net.Port(d.bus, hal::sim::Side::kController)->Send(std::span<const hal::CanFrame>(&f, 1));
    }
  }
  void Tick(hal::TimeNs t_ns) {
    set.ReceiveFrom(ports());
    set.BeginTick();
    set.BeforeStep(1e-3);
    set.AfterStep();
    set.SendTo(t_ns, 1e-3, ports());
  }
  std::vector<hal::CanFrame> Drain(hal::BusId bus) {
    std::vector<hal::CanFrame> got(256);
    got.resize(net.Port(bus, hal::sim::Side::kController)->Receive(got).count);
    return got;
  }

  const drivers::Wiring& wiring;
  hal::sim::SimCanNetwork net;
  std::vector<hal::CanBus*> device_ports;
  std::deque<LockedJoint> joints;
  StillImu imu;
  std::deque<ConstantWrench> loads;
  DeviceSet set;
};

TEST(DeviceSet, RoutesByBusAndIdThenRepliesBeforeSensorFrames) {
  Rig rig;
  EXPECT_EQ(rig.set.actuators().size(), 30u);
  EXPECT_EQ(rig.set.imus().size(), 1u);
  EXPECT_EQ(rig.set.feet().size(), 2u);
  rig.CommandAll();
  rig.Tick(0);
  for (const MitActuator& a : rig.set.actuators()) {
    EXPECT_TRUE(a.motor_on()) << a.wiring().name;
    EXPECT_EQ(a.frames_received(), 1u) << a.wiring().name << ": its own frame only";
  }
  const std::vector<hal::CanFrame> left_leg = rig.Drain(0);
  ASSERT_EQ(left_leg.size(), 7u) << "six replies and the left F/T frame";
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(left_leg[k].id, rig.wiring.reply_id);
    EXPECT_EQ(left_leg[k].data[0], k + 1) << "replies in wiring order";
  }
  EXPECT_EQ(left_leg[6].id, 0x020u);
  const std::vector<hal::CanFrame> torso = rig.Drain(4);
  ASSERT_EQ(torso.size(), 5u);
  EXPECT_EQ(torso[4].id, 0x010u) << "the IMU after the torso replies";
  EXPECT_EQ(rig.set.foreign_frames(), 0u);

  // A frame for an id nobody has on that bus is counted, not delivered.
  const hal::CanFrame stray = testing::SpecialFrame(7, drivers::MitFrameKind::kEnterMotorMode,
                                                    rig.wiring.devices[0].ranges);
  EXPECT_FALSE(rig.set.Deliver(0, stray)) << "bus 0 has ids 1-6";
  EXPECT_TRUE(rig.set.Deliver(2, stray)) << "bus 2 has id 7";
  EXPECT_FALSE(rig.set.Deliver(9, stray)) << "no bus 9";
  EXPECT_EQ(rig.set.foreign_frames(), 2u);
}

TEST(DeviceSet, FaultsAreSetByNameAtRunTime) {
  Rig rig;
  const int knee = rig.set.FindActuator("l_leg_kny");
  ASSERT_GE(knee, 0);
  EXPECT_EQ(rig.set.FindActuator("tail"), -1);
  WireFaults silent;
  silent.silent = true;
  ASSERT_TRUE(rig.set.actuators()[static_cast<std::size_t>(knee)].SetFaults(silent));
  SensorFaults sensor_silent;
  sensor_silent.wire.silent = true;
  ASSERT_TRUE(rig.set.feet()[0].SetFaults(sensor_silent));
  rig.CommandAll();
  rig.Tick(0);
  const std::vector<hal::CanFrame> left_leg = rig.Drain(0);
  ASSERT_EQ(left_leg.size(), 5u) << "the knee and the F/T sensor silent";
  for (const hal::CanFrame& f : left_leg) EXPECT_NE(f.data[0], 4) << "no reply from id 4";
  EXPECT_TRUE(rig.set.actuators()[static_cast<std::size_t>(knee)].motor_on()) << "it still obeys";
  EXPECT_EQ(rig.set.ActuatorAt(0, 4), &rig.set.actuators()[static_cast<std::size_t>(knee)]);
  EXPECT_EQ(rig.set.ActuatorAt(0, 9), nullptr);
}

TEST(DeviceSet, SetUpRefusesTakenIdsMissingBusesAndBadConfigurations) {
  DeviceSet set(2);
  LockedJoint j;
  MitActuatorConfig c;
  c.wiring = testing::ActuatorWiring(3, 1);
  c.bus = testing::kFdBus;
  c.effort_limit_Nm = 10.0;
  EXPECT_EQ(set.AddActuator(c, &j), "");
  EXPECT_NE(set.AddActuator(c, &j).find("taken on bus 1"), std::string::npos);
  c.wiring.bus = 2;
  EXPECT_NE(set.AddActuator(c, &j).find("not one of the set's 2 buses"), std::string::npos);
  c.wiring.bus = 0;
  EXPECT_NE(set.AddActuator(c, nullptr).find("no joint plant"), std::string::npos);
  c.latency_ticks = 9;
  EXPECT_NE(set.AddActuator(c, &j).find("latency"), std::string::npos);
  StillImu imu;
  SensorConfig ic;
  ic.wiring.name = "imu";
  ic.wiring.bus = 1;
  ic.wiring.can_id = 3;
  EXPECT_NE(set.AddImu(ic, &imu).find("taken"), std::string::npos)
      << "sensor frames share the id space";
  ic.wiring.can_id = 0x10;
  EXPECT_EQ(set.AddImu(ic, &imu), "");
  EXPECT_EQ(set.actuators().size(), 1u);
}

TEST(DeviceSet, TickDoesNotAllocate) {
  Rig rig;
  rig.CommandAll();
  rig.Tick(0);
  for (hal::BusId b = 0; b < rig.wiring.buses.size(); ++b) rig.Drain(b);
  std::array<hal::CanFrame, 64> sink{};
  test_support::AllocationCounter counter;
  for (int tick = 1; tick <= 2000; ++tick) {
    rig.CommandAll();
    rig.Tick(tick * hal::kNsPerMs);
    for (hal::BusId b = 0; b < rig.wiring.buses.size(); ++b)
      rig.net.Port(b, hal::sim::Side::kController)->Receive(sink);
  }
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_EQ(rig.set.actuators()[0].frames_received(), 2001u);
}

}  // namespace
}  // namespace fw::sim::devices
