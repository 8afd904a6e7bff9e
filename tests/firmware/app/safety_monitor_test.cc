// safety_monitor_test.cc: trips (stale beyond the limit, bus-off, non-finite values), latching,
// stale-onset counting and the damping command.
#include "firmware/app/safety_monitor.h"

#include <gtest/gtest.h>

#include <array>
#include <limits>

namespace fw::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

SafetyConfig Config(std::uint16_t joints, std::uint16_t limit) {
  SafetyConfig c;
  c.num_joints = joints;
  c.stale_limit_cycles = limit;
  for (std::size_t i = 0; i < joints; ++i) c.damping_kd_Nms_per_rad[i] = 1.0 + static_cast<double>(i);
  return c;
}

hal::SensorFrame Fresh(std::uint16_t joints) {
  hal::SensorFrame s;
  s.num_joints = joints;
  for (std::size_t i = 0; i < joints; ++i) {
    s.joints[i].freshness = hal::Freshness{true, false, 0};
    s.joints[i].q_rad = 0.1 * static_cast<double>(i);
  }
  return s;
}

const std::array<hal::BusState, 2> kBusesOk = {hal::BusState::kErrorActive, hal::BusState::kErrorPassive};

TEST(SafetyMonitor, StaleForMoreThanTheLimitTripsAndLatches) {
  SafetyMonitor m;
  ASSERT_EQ(m.Configure(Config(3, 5)), Status::kOk);
  hal::SensorFrame s = Fresh(3);
  std::uint64_t cycle = 10;
  for (std::uint16_t missed = 1; missed <= 5; ++missed) {
    s.joints[1].freshness = hal::Freshness{true, true, missed};
    EXPECT_FALSE(m.Check(s, kBusesOk, cycle++, true)) << missed << " missed cycles is within the limit";
  }
  s.joints[1].freshness.missed_cycles = 6;
  EXPECT_TRUE(m.Check(s, kBusesOk, cycle, true));
  EXPECT_EQ(m.trip().reason, TripReason::kStaleActuator);
  EXPECT_EQ(m.trip().index, 1);
  EXPECT_EQ(m.trip().cycle, 15u);
  EXPECT_EQ(m.first_stale_cycle(1), 15u);
  s = Fresh(3);
  EXPECT_TRUE(m.Check(s, kBusesOk, cycle + 1, true)) << "latched after the joint answers again";
  EXPECT_STREQ(TripReasonName(m.trip().reason), "stale_actuator");
  m.Reset();
  EXPECT_FALSE(m.tripped());
}

TEST(SafetyMonitor, StaleOnsetsAreCountedOncePerRunOfMisses) {
  SafetyMonitor m;
  ASSERT_EQ(m.Configure(Config(2, 2)), Status::kOk);
  hal::SensorFrame s = Fresh(2);
  s.joints[0].freshness = hal::Freshness{true, true, 3};
  m.Check(s, kBusesOk, 1, true);
  s.joints[0].freshness.missed_cycles = 4;
  s.joints[1].freshness = hal::Freshness{true, true, 3};
  m.Check(s, kBusesOk, 2, true);
  EXPECT_EQ(m.stale_events(), 2u);
  s = Fresh(2);
  m.Check(s, kBusesOk, 3, true);
  s.joints[0].freshness = hal::Freshness{true, true, 3};
  m.Check(s, kBusesOk, 4, true);
  EXPECT_EQ(m.stale_events(), 3u) << "joint 0 went stale a second time";
  EXPECT_EQ(m.first_stale_cycle(0), 1u);
  EXPECT_EQ(m.trip().index, 0) << "the first cause is kept";
}

TEST(SafetyMonitor, StaleJointsDoNotTripBeforeStartUp) {
  SafetyMonitor m;
  ASSERT_EQ(m.Configure(Config(1, 1)), Status::kOk);
  hal::SensorFrame s = Fresh(1);
  s.joints[0].freshness = hal::Freshness{false, true, 50};
  EXPECT_FALSE(m.Check(s, kBusesOk, 1, /*armed=*/false));
  EXPECT_EQ(m.stale_events(), 0u);
  EXPECT_TRUE(m.Check(s, kBusesOk, 2, /*armed=*/true)) << "already over the limit when armed";
}

TEST(SafetyMonitor, BusOffTripsWithTheBus) {
  SafetyMonitor m;
  ASSERT_EQ(m.Configure(Config(1, 5)), Status::kOk);
  const std::array<hal::BusState, 3> buses = {hal::BusState::kErrorActive, hal::BusState::kErrorWarning,
                                              hal::BusState::kBusOff};
  EXPECT_TRUE(m.Check(Fresh(1), buses, 7, false)) << "bus-off counts before start-up too";
  EXPECT_EQ(m.trip().reason, TripReason::kBusOff);
  EXPECT_EQ(m.trip().index, 2);
}

TEST(SafetyMonitor, EveryNonFiniteSensorValueTrips) {
  struct Case {
    const char* what;
    void (*poison)(hal::SensorFrame*);
    int index;
  };
  const Case cases[] = {
      {"joint q", [](hal::SensorFrame* s) { s->joints[1].q_rad = kNaN; }, 1},
      {"joint qd", [](hal::SensorFrame* s) { s->joints[0].qd_radps = kInf; }, 0},
      {"joint tau", [](hal::SensorFrame* s) { s->joints[1].tau_Nm = -kInf; }, 1},
      {"imu quaternion", [](hal::SensorFrame* s) { s->imu.quat_wxyz[2] = kNaN; }, -1},
      {"imu gyro", [](hal::SensorFrame* s) { s->imu.gyro_radps[0] = kInf; }, -1},
      {"imu accel", [](hal::SensorFrame* s) { s->imu.accel_mps2[1] = kNaN; }, -1},
      {"left foot force", [](hal::SensorFrame* s) { s->foot_wrench[0].force_N[2] = kNaN; }, -2},
      {"right foot torque", [](hal::SensorFrame* s) { s->foot_wrench[1].torque_Nm[0] = kInf; }, -3},
  };
  for (const Case& c : cases) {
    SafetyMonitor m;
    ASSERT_EQ(m.Configure(Config(2, 5)), Status::kOk);
    hal::SensorFrame s = Fresh(2);
    EXPECT_FALSE(m.Check(s, kBusesOk, 1, true)) << c.what;
    c.poison(&s);
    EXPECT_TRUE(m.Check(s, kBusesOk, 2, true)) << c.what;
    EXPECT_EQ(m.trip().reason, TripReason::kNonFiniteSensor) << c.what;
    EXPECT_EQ(m.trip().index, c.index) << c.what;
  }
}

TEST(SafetyMonitor, DampingIsZeroStiffnessPositiveDampingNoFeedForward) {
  SafetyMonitor m;
  ASSERT_EQ(m.Configure(Config(3, 5)), Status::kOk);
  hal::CommandFrame cmd;
  cmd.num_joints = 3;
  for (std::size_t i = 0; i < 3; ++i) cmd.joints[i] = hal::JointCommand{0.5, 1.0, 300.0, 7.0, 12.0};
  m.ApplyDamping(&cmd);
  EXPECT_TRUE(cmd.motors_enabled);
  EXPECT_EQ(cmd.num_joints, 3);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(cmd.joints[i].kp_Nm_per_rad, 0.0);
    EXPECT_EQ(cmd.joints[i].kd_Nms_per_rad, 1.0 + static_cast<double>(i));
    EXPECT_EQ(cmd.joints[i].tau_ff_Nm, 0.0);
    EXPECT_EQ(cmd.joints[i].qd_radps, 0.0);
  }
}

TEST(SafetyMonitor, BadConfigurationsAreRefused) {
  SafetyMonitor m;
  SafetyConfig c = Config(2, 5);
  c.damping_kd_Nms_per_rad[1] = 0.0;
  EXPECT_EQ(m.Configure(c), Status::kInvalidInput);
  c = Config(2, 0);
  EXPECT_EQ(m.Configure(c), Status::kInvalidInput);
  c = Config(2, 5);
  c.damping_kd_Nms_per_rad[0] = kNaN;
  EXPECT_EQ(m.Configure(c), Status::kInvalidInput);
  c.num_joints = hal::kMaxJoints + 1;
  EXPECT_EQ(m.Configure(c), Status::kInvalidInput);
  EXPECT_FALSE(m.Check(Fresh(2), kBusesOk, 1, true)) << "an unconfigured monitor does not trip";
}

}  // namespace
}  // namespace fw::app
