// hold_posture_test.cc: the hold-posture behaviour's phases, ramp (against finite differences),
// validation and safe outputs, and the standing configuration against limits and actuator ranges.
#include "firmware/behaviour/hold_posture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "drivers/wiring.h"
#include "firmware/behaviour/standing_posture.h"
#include "gen/robot_model.h"
#include "tests/support/alloc_counter.h"

namespace fw::behaviour {
namespace {

HoldPostureConfig TwoJoints() {
  HoldPostureConfig c;
  c.num_joints = 2;
  c.q_nominal_rad[0] = 0.5;
  c.q_nominal_rad[1] = -0.2;
  c.kp_Nm_per_rad = {100.0, 200.0};
  c.kd_Nms_per_rad = {2.0, 3.0};
  c.q_lower_rad = {-1.0, -1.0};
  c.q_upper_rad = {1.0, 1.0};
  c.ramp_s = 2.0;
  return c;
}

hal::SensorFrame Sensors(double q0, double q1, bool valid) {
  hal::SensorFrame s;
  s.num_joints = 2;
  s.joints[0].q_rad = q0;
  s.joints[1].q_rad = q1;
  s.joints[0].freshness.valid = s.joints[1].freshness.valid = valid;
  return s;
}

TEST(HoldPosture, UnconfiguredDisablesMotors) {
  HoldPosture h;
  hal::CommandFrame out;
  out.motors_enabled = true;
  EXPECT_EQ(h.Step(Sensors(0, 0, true), 0.0, &out), Status::kNotReady);
  EXPECT_FALSE(out.motors_enabled);
  EXPECT_EQ(out.num_joints, 0);
}

TEST(HoldPosture, ConfigureRejectsBadConfigurations) {
  HoldPosture h;
  HoldPostureConfig c = TwoJoints();
  c.q_nominal_rad[1] = 1.5;  // outside [-1, 1]
  EXPECT_EQ(h.Configure(c), Status::kInvalidInput);
  c = TwoJoints();
  c.kp_Nm_per_rad[0] = -1.0;
  EXPECT_EQ(h.Configure(c), Status::kInvalidInput);
  c = TwoJoints();
  c.kd_Nms_per_rad[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(h.Configure(c), Status::kInvalidInput);
  c = TwoJoints();
  c.num_joints = hal::kMaxJoints + 1;
  EXPECT_EQ(h.Configure(c), Status::kInvalidInput);
  EXPECT_EQ(h.phase(), HoldPosture::Phase::kUnconfigured);
  EXPECT_EQ(h.Configure(TwoJoints()), Status::kOk);
  EXPECT_EQ(h.phase(), HoldPosture::Phase::kWaiting);
}

TEST(HoldPosture, WaitsWithDampingUntilEveryJointReported) {
  HoldPosture h;
  ASSERT_EQ(h.Configure(TwoJoints()), Status::kOk);
  hal::CommandFrame out;
  hal::SensorFrame s = Sensors(0.1, 0.1, false);
  s.joints[0].freshness.valid = true;  // one of two
  EXPECT_EQ(h.Step(s, 0.0, &out), Status::kOk);
  EXPECT_EQ(h.phase(), HoldPosture::Phase::kWaiting);
  EXPECT_TRUE(out.motors_enabled);
  EXPECT_EQ(out.joints[0].kp_Nm_per_rad, 0.0);
  EXPECT_EQ(out.joints[1].kd_Nms_per_rad, 3.0);
}

TEST(HoldPosture, RampsFromTheMeasuredPostureAlongASmoothstepThenHolds) {
  HoldPosture h;
  const HoldPostureConfig c = TwoJoints();
  ASSERT_EQ(h.Configure(c), Status::kOk);
  hal::CommandFrame out;
  const double t0 = 3.0;
  // Joint 1 starts beyond its limit: the ramp starts from the clamped value (-1).
  ASSERT_EQ(h.Step(Sensors(-0.3, -1.4, true), t0, &out), Status::kOk);
  EXPECT_EQ(h.phase(), HoldPosture::Phase::kRamping);
  EXPECT_DOUBLE_EQ(out.joints[0].q_rad, -0.3);
  EXPECT_DOUBLE_EQ(out.joints[1].q_rad, -1.0);
  EXPECT_EQ(out.joints[0].kp_Nm_per_rad, 100.0);
  // Midway: smoothstep(0.5) = 0.5.
  ASSERT_EQ(h.Step(Sensors(0, 0, true), t0 + 1.0, &out), Status::kOk);
  EXPECT_NEAR(out.joints[0].q_rad, -0.3 + 0.5 * 0.8, 1e-12);
  // qd_d is the derivative of q_d: compare with a central finite difference (h = 1e-5 s, the
  // smoothstep's third derivative bounds the error far below 1e-8 rad/s).
  HoldPosture probe;
  ASSERT_EQ(probe.Configure(c), Status::kOk);
  hal::CommandFrame a, b, mid;
  EXPECT_EQ(probe.Step(Sensors(-0.3, -1.4, true), t0, &a), fw::Status::kOk);
  const double t = t0 + 0.7, dt = 1e-5;
  EXPECT_EQ(probe.Step(Sensors(0, 0, true), t - dt, &a), fw::Status::kOk);
  EXPECT_EQ(probe.Step(Sensors(0, 0, true), t, &mid), fw::Status::kOk);
  EXPECT_EQ(probe.Step(Sensors(0, 0, true), t + dt, &b), fw::Status::kOk);
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(mid.joints[j].qd_radps, (b.joints[j].q_rad - a.joints[j].q_rad) / (2 * dt), 1e-6);
  }
  // End of the ramp: nominal, zero velocity, holding from then on.
  ASSERT_EQ(h.Step(Sensors(0, 0, true), t0 + 2.0, &out), Status::kOk);
  EXPECT_EQ(h.phase(), HoldPosture::Phase::kHolding);
  EXPECT_DOUBLE_EQ(out.joints[0].q_rad, 0.5);
  EXPECT_DOUBLE_EQ(out.joints[1].q_rad, -0.2);
  EXPECT_NEAR(out.joints[0].qd_radps, 0.0, 1e-12);
  // Holding needs no fresh data: stale, even invalid joints keep the nominal command.
  ASSERT_EQ(h.Step(Sensors(9, 9, false), t0 + 5.0, &out), Status::kOk);
  EXPECT_DOUBLE_EQ(out.joints[1].q_rad, -0.2);
  EXPECT_DOUBLE_EQ(out.joints[1].kp_Nm_per_rad, 200.0);
}

TEST(HoldPosture, BadInputsGiveDefinedOutputs) {
  HoldPosture h;
  ASSERT_EQ(h.Configure(TwoJoints()), Status::kOk);
  hal::CommandFrame out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Non-finite entry posture: keeps waiting (damping).
  EXPECT_EQ(h.Step(Sensors(nan, 0.0, true), 0.0, &out), Status::kInvalidInput);
  EXPECT_EQ(h.phase(), HoldPosture::Phase::kWaiting);
  EXPECT_EQ(out.joints[0].kp_Nm_per_rad, 0.0);
  // Wrong joint count before the ramp: motors off.
  hal::SensorFrame wrong = Sensors(0, 0, true);
  wrong.num_joints = 3;
  EXPECT_EQ(h.Step(wrong, 0.0, &out), Status::kInvalidInput);
  EXPECT_FALSE(out.motors_enabled);
  // After the ramp started: the nominal hold.
  EXPECT_EQ(h.Step(Sensors(0, 0, true), 1.0, &out), fw::Status::kOk);
  EXPECT_EQ(h.Step(wrong, 1.5, &out), Status::kInvalidInput);
  EXPECT_TRUE(out.motors_enabled);
  EXPECT_DOUBLE_EQ(out.joints[0].q_rad, 0.5);
  // Non-finite time: the previous command again.
  const hal::CommandFrame before = out;
  EXPECT_EQ(h.Step(Sensors(0, 0, true), nan, &out), Status::kInvalidInput);
  EXPECT_EQ(out.joints[0].q_rad, before.joints[0].q_rad);
}

TEST(HoldPosture, StepDoesNotAllocate) {
  HoldPosture h;
  ASSERT_EQ(h.Configure(TwoJoints()), Status::kOk);
  hal::CommandFrame out;
  const hal::SensorFrame s = Sensors(0.2, 0.1, true);
  test_support::AllocationCounter counter;
  for (int i = 0; i < 10000; ++i) EXPECT_EQ(h.Step(s, 1e-3 * i, &out), fw::Status::kOk);
  EXPECT_EQ(counter.allocations(), 0);
}

TEST(StandingPosture, NominalPostureIsInsideLimitsAndGainsFitTheActuatorRanges) {
  HoldPostureConfig c;
  ASSERT_EQ(MakeStandingHoldConfig(&c), Status::kOk);
  ASSERT_EQ(c.num_joints, RobotModel::kNumJoints);
  HoldPosture h;
  EXPECT_EQ(h.Configure(c), Status::kOk);
  const drivers::Wiring& w = drivers::DefaultWiring();
  double sum_left = 0.0;
  for (int i = 0; i < RobotModel::kNumJoints; ++i) {
    const auto& j = RobotModel::kJoints[static_cast<std::size_t>(i)];
    EXPECT_GE(c.q_nominal_rad[i], j.lower + 0.05 - 1e-12) << j.name;
    EXPECT_LE(c.q_nominal_rad[i], j.upper - 0.05 + 1e-12) << j.name;
    const int d = drivers::FindDevice(w, j.name, drivers::DeviceKind::kActuator);
    ASSERT_GE(d, 0) << j.name << " has no actuator";
    const drivers::MitRanges& r = w.devices[static_cast<std::size_t>(d)].ranges;
    EXPECT_LE(c.kp_Nm_per_rad[i], r.kp_max_Nm_per_rad) << j.name;
    EXPECT_LE(c.kd_Nms_per_rad[i], r.kd_max_Nms_per_rad) << j.name;
    EXPECT_GE(r.tau_max_Nm, j.effort_limit) << j.name << ": torque range below the URDF effort";
    const std::string_view n = j.name;
    if (n == "l_leg_hpy" || n == "l_leg_kny" || n == "l_leg_aky") sum_left += c.q_nominal_rad[i];
  }
  EXPECT_NEAR(sum_left, 0.0, 1e-12) << "hip + knee + ankle pitch = 0 keeps the sole level";
}

}  // namespace
}  // namespace fw::behaviour
