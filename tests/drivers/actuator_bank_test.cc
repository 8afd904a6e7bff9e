// actuator_bank_test.cc: the bank's bus cycle over the sim network: motor-mode sequencing,
// reply decoding by actuator id across buses, stale detection, sensors, and no allocation.
#include "drivers/actuator_bank.h"

#include <gtest/gtest.h>

#include <array>

#include "drivers/robot_io.h"
#include "hal/sim/sim_can_network.h"
#include "tests/drivers/test_devices.h"
#include "tests/support/alloc_counter.h"

namespace fw::drivers {
namespace {

// The default wiring's 30 joints in an order different from the wiring table.
constexpr std::array<const char*, 30> kJoints = {
    "back_bkz", "back_bky", "back_bkx", "l_arm_shz", "l_arm_shx", "l_arm_ely", "l_arm_elx",
    "l_arm_wry", "l_arm_wrx", "l_arm_wry2", "neck_ry", "r_arm_shz", "r_arm_shx", "r_arm_ely",
    "r_arm_elx", "r_arm_wry", "r_arm_wrx", "r_arm_wry2", "l_leg_hpz", "l_leg_hpx", "l_leg_hpy",
    "l_leg_kny", "l_leg_aky", "l_leg_akx", "r_leg_hpz", "r_leg_hpx", "r_leg_hpy", "r_leg_kny",
    "r_leg_aky", "r_leg_akx"};

struct Rig {
  Rig() : net(DefaultWiring().buses.size(), nullptr), devices(DefaultWiring(), &net) {
    for (std::size_t b = 0; b < DefaultWiring().buses.size(); ++b) {
      ports[b] = net.Port(static_cast<hal::BusId>(b), hal::sim::Side::kController);
    }
  }
  std::span<hal::CanBus* const> buses() const {
    return std::span<hal::CanBus* const>(ports.data(), DefaultWiring().buses.size());
  }
  hal::sim::SimCanNetwork net;
  testing::FakeDevices devices;
  std::array<hal::CanBus*, hal::kMaxBuses> ports{};
};

hal::CommandFrame Commands(bool enabled) {
  hal::CommandFrame c;
  c.motors_enabled = enabled;
  c.num_joints = kJoints.size();
  for (std::size_t i = 0; i < kJoints.size(); ++i) {
    c.joints[i] = hal::JointCommand{0.1, 0.0, 10.0 * static_cast<double>(i + 1), 1.0, 0.0};
  }
  return c;
}

TEST(ActuatorBank, InitRejectsUnknownJointsAndBusMismatch) {
  Rig rig;
  ActuatorBank bank;
  const std::array<const char*, 2> bad = {"l_leg_kny", "tail_joint"};
  EXPECT_EQ(bank.Init(DefaultWiring(), rig.buses(), bad), Status::kNotFound);
  EXPECT_EQ(bank.ReceiveReplies(nullptr), Status::kNotReady);
  EXPECT_EQ(bank.Init(DefaultWiring(), rig.buses().first(2), kJoints), Status::kInvalidInput);
  EXPECT_EQ(bank.Init(DefaultWiring(), rig.buses(), kJoints), Status::kOk);
  EXPECT_EQ(bank.num_actuators(), 30u);
}

TEST(ActuatorBank, EntersMotorModeThenSendsCommandsAndDecodesRepliesById) {
  Rig rig;
  ActuatorBank bank;
  ASSERT_EQ(bank.Init(DefaultWiring(), rig.buses(), kJoints), Status::kOk);
  const hal::CommandFrame cmd = Commands(true);

  // Tick 0: nothing received yet; every actuator is stale and gets enter-motor-mode.
  EXPECT_EQ(bank.ReceiveReplies(nullptr), Status::kOk);
  EXPECT_EQ(bank.num_stale(), 30u);
  EXPECT_FALSE(bank.joint(0).freshness.valid);
  EXPECT_EQ(bank.SendCommands(cmd), Status::kOk);
  rig.devices.Cycle();
  for (std::size_t i = 0; i < kJoints.size(); ++i) {
    const DeviceWiring& w = bank.wiring_of(i);
    EXPECT_EQ(rig.devices.last_kind[w.bus][w.can_id], MitFrameKind::kEnterMotorMode) << kJoints[i];
  }
  // Tick 1: the replies confirm motor mode; commands go out.
  rig.devices.stream_sensors = false;
  EXPECT_EQ(bank.ReceiveReplies(nullptr), Status::kOk);
  EXPECT_EQ(bank.num_stale(), 0u);
  for (std::size_t i = 0; i < kJoints.size(); ++i) {
    EXPECT_EQ(bank.motor_state(i), MotorState::kOn);
    EXPECT_TRUE(bank.joint(i).freshness.valid);
    // The fake actuator reports q = 0.01 * its id: the reply landed on the right joint.
    EXPECT_NEAR(bank.joint(i).q_rad, 0.01 * bank.wiring_of(i).can_id, 25.0 / 65535.0) << kJoints[i];
  }
  EXPECT_EQ(bank.SendCommands(cmd), Status::kOk);
  rig.devices.Cycle();
  EXPECT_EQ(bank.ReceiveReplies(nullptr), Status::kOk);
  for (std::size_t i = 0; i < kJoints.size(); ++i) {
    const DeviceWiring& w = bank.wiring_of(i);
    ASSERT_EQ(rig.devices.last_kind[w.bus][w.can_id], MitFrameKind::kCommand);
    const double kp = 10.0 * static_cast<double>(i + 1);
    EXPECT_NEAR(rig.devices.last_cmd[w.bus][w.can_id].kp_Nm_per_rad, kp,
                0.5 * w.ranges.kp_max_Nm_per_rad / 4095.0 + 1e-9) << kJoints[i];
    EXPECT_NEAR(rig.devices.last_cmd[w.bus][w.can_id].q_rad, 0.1, 0.5 * 25.0 / 65535.0 + 1e-12);
    // The reply's torque field echoes the decoded kp (fake device), clamped to the torque
    // range: half a kp code plus half a torque code.
    const double echo = kp < w.ranges.tau_max_Nm ? kp : w.ranges.tau_max_Nm;
    const double tol = 0.5 * w.ranges.kp_max_Nm_per_rad / 4095.0 + 0.5 * 2.0 * w.ranges.tau_max_Nm / 4095.0;
    EXPECT_NEAR(bank.joint(i).tau_Nm, echo, tol + 1e-9) << kJoints[i];
  }
}

TEST(ActuatorBank, MissingReplyMarksOnlyThatActuatorStaleAndReentersAfterSilence) {
  Rig rig;
  ActuatorBank bank;
  ASSERT_EQ(bank.Init(DefaultWiring(), rig.buses(), kJoints), Status::kOk);
  const hal::CommandFrame cmd = Commands(true);
  for (int tick = 0; tick < 3; ++tick) {
    EXPECT_EQ(bank.ReceiveReplies(nullptr), fw::Status::kOk);
    EXPECT_EQ(bank.SendCommands(cmd), fw::Status::kOk);
    rig.devices.Cycle();
  }
  EXPECT_EQ(bank.ReceiveReplies(nullptr), fw::Status::kOk);
  ASSERT_EQ(bank.num_stale(), 0u);
  // l_leg_kny (bus 0, id 4) falls silent.
  const std::size_t knee = 21;
  ASSERT_STREQ(kJoints[knee], "l_leg_kny");
  rig.devices.silent[0][4] = true;
  const double q_before = bank.joint(knee).q_rad;
  for (int tick = 1; tick <= ActuatorBank::kReenterAfterCycles; ++tick) {
    EXPECT_EQ(bank.SendCommands(cmd), fw::Status::kOk);
    rig.devices.Cycle();
    EXPECT_EQ(bank.ReceiveReplies(nullptr), fw::Status::kOk);
    EXPECT_EQ(bank.num_stale(), 1u);
    EXPECT_TRUE(bank.joint(knee).freshness.stale);
    EXPECT_TRUE(bank.joint(knee).freshness.valid) << "old data is still valid, only stale";
    EXPECT_EQ(bank.joint(knee).freshness.missed_cycles, tick);
    EXPECT_EQ(bank.joint(knee).q_rad, q_before) << "stale joints keep their last value";
    EXPECT_FALSE(bank.joint(knee - 1).freshness.stale);
  }
  // After kReenterAfterCycles silent cycles the bank sends enter-motor-mode again.
  EXPECT_EQ(bank.SendCommands(cmd), fw::Status::kOk);
  EXPECT_EQ(bank.counters().reenters, 1u);
  EXPECT_EQ(bank.motor_state(knee), MotorState::kEntering);
  rig.devices.silent[0][4] = false;
  rig.devices.Cycle();
  EXPECT_EQ(rig.devices.last_kind[0][4], MitFrameKind::kEnterMotorMode);
  EXPECT_EQ(bank.ReceiveReplies(nullptr), fw::Status::kOk);
  EXPECT_FALSE(bank.joint(knee).freshness.stale);
  EXPECT_EQ(bank.motor_state(knee), MotorState::kOn);
}

TEST(ActuatorBank, DisabledOrMalformedCommandsSendExitMotorMode) {
  Rig rig;
  ActuatorBank bank;
  ASSERT_EQ(bank.Init(DefaultWiring(), rig.buses(), kJoints), Status::kOk);
  hal::CommandFrame cmd = Commands(false);
  EXPECT_EQ(bank.SendCommands(cmd), Status::kOk);
  rig.devices.Cycle();
  EXPECT_EQ(rig.devices.last_kind[2][1], MitFrameKind::kExitMotorMode);
  cmd = Commands(true);
  cmd.num_joints = 29;
  EXPECT_EQ(bank.SendCommands(cmd), Status::kInvalidInput);
  rig.devices.Cycle();
  EXPECT_EQ(rig.devices.last_kind[2][1], MitFrameKind::kExitMotorMode);
  EXPECT_EQ(bank.motor_state(0), MotorState::kOff);
}

TEST(RobotIo, FillsJointsImuAndFootWrenchesAndFlagsStaleSensors) {
  Rig rig;
  RobotIo io;
  ASSERT_EQ(io.Init(DefaultWiring(), rig.buses(), kJoints), Status::kOk);
  hal::SensorFrame s;
  const hal::CommandFrame cmd = Commands(true);
  for (int tick = 0; tick < 2; ++tick) {
    EXPECT_EQ(io.Receive(tick * hal::kNsPerMs, &s), fw::Status::kOk);
    EXPECT_EQ(io.Send(cmd), fw::Status::kOk);
    rig.devices.Cycle();
  }
  ASSERT_EQ(io.Receive(2 * hal::kNsPerMs, &s), Status::kOk);
  EXPECT_EQ(s.t_ns, 2 * hal::kNsPerMs);
  EXPECT_EQ(s.num_joints, 30);
  EXPECT_FALSE(s.imu.freshness.stale);
  EXPECT_NEAR(s.imu.accel_mps2[2], 9.8, 2e-3);
  EXPECT_FALSE(s.foot_wrench[hal::kLeftFoot].freshness.stale);
  EXPECT_DOUBLE_EQ(s.foot_wrench[hal::kLeftFoot].force_N[2], 100.0);
  EXPECT_DOUBLE_EQ(s.foot_wrench[hal::kRightFoot].force_N[2], 200.0);
  EXPECT_EQ(io.bank().counters().unknown_frames, 0u);
  // Sensors stop streaming: they go stale, keep their last value, joints stay fresh.
  rig.devices.stream_sensors = false;
  EXPECT_EQ(io.Send(cmd), fw::Status::kOk);
  rig.devices.Cycle();
  EXPECT_EQ(io.Receive(3 * hal::kNsPerMs, &s), fw::Status::kOk);
  EXPECT_TRUE(s.imu.freshness.stale);
  EXPECT_EQ(s.imu.freshness.missed_cycles, 1);
  EXPECT_TRUE(s.foot_wrench[hal::kRightFoot].freshness.stale);
  EXPECT_DOUBLE_EQ(s.foot_wrench[hal::kRightFoot].force_N[2], 200.0);
  EXPECT_FALSE(s.joints[0].freshness.stale);
}

TEST(RobotIo, CycleDoesNotAllocate) {
  Rig rig;
  RobotIo io;
  ASSERT_EQ(io.Init(DefaultWiring(), rig.buses(), kJoints), Status::kOk);
  hal::SensorFrame s;
  const hal::CommandFrame cmd = Commands(true);
  test_support::AllocationCounter counter;
  for (int tick = 0; tick < 2000; ++tick) {
    EXPECT_EQ(io.Receive(tick, &s), fw::Status::kOk);
    EXPECT_EQ(io.Send(cmd), fw::Status::kOk);
    rig.devices.Cycle();
  }
  EXPECT_EQ(counter.allocations(), 0);
}

}  // namespace
}  // namespace fw::drivers
