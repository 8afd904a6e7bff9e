// safety_test.cc: the robot's own loop in the simulation reacts to faults and falls: a bus in
// bus-off trips the safety monitor in the same cycle and every actuator is damped from then on;
// a push the standing controller cannot absorb is detected as a fall, the controller stops and
// the runtime damps; in both cases the robot comes down and the simulation stays finite; the
// run's verdict says FELL (exit status 1). Faults given as `sim --fault` reach the firmware only
// through the simulated wire: a silent actuator trips the monitor as stale within its limit, an
// IMU sending NaN takes the controller out of whole-body control; neither resumes by itself. The
// same reactions while walking and while reaching, and stuck sensors.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "firmware/app/robot_runtime.h"
#include "firmware/app/safety_monitor.h"
#include "firmware/controller/controller.h"
#include "sim_host/lockstep_runner.h"
#include "sim_host/run_verdict.h"
#include "sim_host/sim_options.h"

namespace fw::sim {
namespace {

// The plant stays a plant: every joint and the pelvis finite, the pelvis not through the floor.
void ExpectFinitePlant(const LockstepRunner& r) {
  const Vec3 p = r.world().LinkPose(r.robot().root_link()).translation();
  EXPECT_TRUE(p.allFinite());
  EXPECT_GT(p.z(), 0.0);
  for (std::size_t i = 0; i < r.num_joints(); ++i) {
    EXPECT_TRUE(std::isfinite(r.world().JointPosition(r.plant_joint(i))));
    EXPECT_LT(std::fabs(r.world().JointVelocity(r.plant_joint(i))), 100.0);
  }
}

// True when every joint of the last command is the damping command (kp = 0, kd > 0, no torque).
bool AllDamping(const hal::CommandFrame& c) {
  for (std::size_t i = 0; i < c.num_joints; ++i) {
    const hal::JointCommand& j = c.joints[i];
    if (j.kp_Nm_per_rad != 0.0 || !(j.kd_Nms_per_rad > 0.0) || j.tau_ff_Nm != 0.0) return false;
  }
  return c.num_joints > 0 && c.motors_enabled;
}

// Options as the command line gives them.
SimOptions Parsed(std::vector<const char*> args) {
  args.insert(args.begin(), "sim");
  SimOptions o;
  std::string error, help;
  EXPECT_EQ(ParseSimArgs(static_cast<int>(args.size()), args.data(), &o, &error, &help), 0) << error;
  return o;
}

int FirmwareJoint(const LockstepRunner& r, const char* name) {
  for (std::size_t i = 0; i < r.num_joints(); ++i) {
    if (r.robot().joints()[r.plant_joint(i)].name == name) return static_cast<int>(i);
  }
  return -1;
}

TEST(SimSafety, BusOffDampsEveryActuatorInTheSameCycleAndTheRobotComesDownSafely) {
  const SimOptions o = Parsed({"--scenario", "stand", "--duration", "6", "--quiet"});
  LockstepRunner r;
  std::string error;
  ASSERT_TRUE(r.Init(o, &error)) << error;
  std::uint64_t fault_cycle = 0;
  while (!r.finished()) {
    if (fault_cycle == 0 && r.time_s() >= 3.0) {
      ASSERT_EQ(r.network().SetBusOff(0, true), Status::kOk);  // the left leg's bus
      fault_cycle = r.runtime().cycle();
    }
    r.Tick();
    if (fault_cycle > 0 && r.runtime().cycle() == fault_cycle + 1) {
      EXPECT_TRUE(r.runtime().safety().tripped()) << "tripped in the cycle that saw the bus-off";
      EXPECT_TRUE(AllDamping(r.last_commands()));
    }
  }
  const app::TripInfo& trip = r.runtime().safety().trip();
  EXPECT_EQ(trip.reason, app::TripReason::kBusOff);
  EXPECT_EQ(trip.index, 0);
  EXPECT_EQ(trip.cycle, fault_cycle);
  EXPECT_EQ(r.runtime().stats().first_damping_cycle, fault_cycle);
  EXPECT_TRUE(AllDamping(r.last_commands())) << "latched: never resumes by itself";
  ExpectFinitePlant(r);
}

TEST(SimSafety, AFallIsDetectedTheControllerStopsAndTheRuntimeDamps) {
  // 200 N s at t = 2.5 s: far beyond the 70-80 N s the stand recovers.
  const double push_t_s = 2.5;
  const SimOptions o = Parsed({"--scenario", "stand", "--duration", "5", "--quiet", "--push",
                               "t=2.5,body=pelvis,fx=2000,fy=0,fz=0,dur=0.1"});
  LockstepRunner r;
  std::string error;
  ASSERT_TRUE(r.Init(o, &error)) << error;
  double tilt_over_t = -1.0;  // plant truth: the pelvis more than 0.7 rad from upright
  while (!r.finished()) {
    r.Tick();
    const Mat3 rot = r.world().LinkPose(r.robot().root_link()).linear();
    if (tilt_over_t < 0.0 && std::acos(std::fmin(1.0, rot(2, 2))) > 0.7) tilt_over_t = r.time_s();
  }
  const controller::ControllerStats& cs = r.controller().stats();
  ASSERT_EQ(r.controller().mode(), controller::ControllerMode::kStopped);
  EXPECT_NE(cs.stop_reason, controller::FallReason::kNone);
  EXPECT_GT(cs.stop_t_s, push_t_s);
  // Detected before the pelvis is 40 degrees down, or at most 50 ms after (the confirm ticks).
  ASSERT_GT(tilt_over_t, 0.0) << "the push did not topple the robot: the test cannot check detection";
  EXPECT_LT(cs.stop_t_s, tilt_over_t + 0.05) << controller::FallReasonName(cs.stop_reason);
  const app::TripInfo& trip = r.runtime().safety().trip();
  EXPECT_EQ(trip.reason, app::TripReason::kControllerStop);
  EXPECT_TRUE(AllDamping(r.last_commands()));
  ExpectFinitePlant(r);
  const Verdict v = JudgeRun(o, r.stats());
  EXPECT_EQ(v.outcome, Outcome::kFell) << v.text;
  EXPECT_EQ(v.exit_status, 1);
}

TEST(SimSafety, FaultOptionSilentActuatorTripsAsStaleWithinItsLimitAndDamps) {
  const SimOptions o = Parsed({"--scenario", "stand", "--duration", "3.5", "--quiet", "--fault",
                               "t=2.5,kind=silent,target=l_leg_kny"});
  LockstepRunner r;
  std::string error;
  ASSERT_TRUE(r.Init(o, &error)) << error;
  while (!r.finished()) r.Tick();
  const app::TripInfo& trip = r.runtime().safety().trip();
  ASSERT_EQ(trip.reason, app::TripReason::kStaleActuator) << app::TripReasonName(trip.reason);
  EXPECT_EQ(trip.index, FirmwareJoint(r, "l_leg_kny"));
  // Silent from cycle 2500 on; stale_cycles=5 in the configuration: more than 5 missed cycles.
  const std::uint64_t silent_cycle = 2500;
  EXPECT_GT(trip.cycle, silent_cycle + 5);
  EXPECT_LE(trip.cycle, silent_cycle + 8);
  EXPECT_TRUE(AllDamping(r.last_commands())) << "latched: never resumes by itself";
  EXPECT_EQ(r.faults().switches(), 1);
  EXPECT_EQ(r.faults().active(), 1);
  ExpectFinitePlant(r);
}

TEST(SimSafety, FaultOptionImuSendingNaNEndsWholeBodyControlAndItDoesNotResume) {
  const SimOptions o = Parsed({"--scenario", "stand", "--duration", "4", "--quiet", "--fault",
                               "t=2.5,kind=sensor_nan,target=imu,dur=0.5"});
  LockstepRunner r;
  std::string error;
  ASSERT_TRUE(r.Init(o, &error)) << error;
  double left_balance_t = -1.0;
  while (!r.finished()) {
    r.Tick();
    if (left_balance_t < 0.0 && r.time_s() > 2.0 && r.controller().mode() != controller::ControllerMode::kBalance) {
      left_balance_t = r.time_s();
    }
  }
  ASSERT_GT(left_balance_t, 0.0) << "the controller kept balancing on a NaN IMU";
  EXPECT_GE(left_balance_t, 2.5);
  EXPECT_LT(left_balance_t, 2.5 + 0.05) << "within 50 ticks";
  EXPECT_NE(r.controller().mode(), controller::ControllerMode::kBalance) << "the IMU is back, motion is not";
  EXPECT_EQ(r.faults().switches(), 2);
  EXPECT_EQ(r.faults().active(), 0);
  ExpectFinitePlant(r);
}

// The fault reactions do not depend on the behaviour: while walking (in single support, one foot
// in the air) a bus-off damps every actuator in the cycle that saw it, and an IMU sending NaN ends
// whole-body control within 50 ticks; while reaching, a silent arm actuator trips as stale.
TEST(SimSafety, BusOffWhileWalkingDampsEveryActuatorInTheSameCycle) {
  const SimOptions o = Parsed({"--scenario", "walk", "--walk-speed", "0.4", "--duration", "5", "--quiet"});
  LockstepRunner r;
  std::string error;
  ASSERT_TRUE(r.Init(o, &error)) << error;
  std::uint64_t fault_cycle = 0;
  std::uint32_t steps_before = 0;
  while (!r.finished()) {
    const walking::WalkingBehaviour& w = r.controller().walking();
    // Two steps into the walk, in single support.
    if (fault_cycle == 0 && w.gait().counters().steps >= 2 && w.mode() == walking::WalkMode::kWalking &&
        w.gait().swinging()) {
      steps_before = w.gait().counters().steps;
      ASSERT_EQ(r.network().SetBusOff(1, true), Status::kOk);  // the right leg's bus
      fault_cycle = r.runtime().cycle();
    }
    r.Tick();
    if (fault_cycle > 0 && r.runtime().cycle() == fault_cycle + 1) {
      EXPECT_TRUE(r.runtime().safety().tripped()) << "tripped in the cycle that saw the bus-off";
      EXPECT_TRUE(AllDamping(r.last_commands()));
    }
  }
  ASSERT_GT(fault_cycle, 0u) << "the robot never walked two steps: the test cannot check the walk";
  EXPECT_GE(steps_before, 2u);
  const app::TripInfo& trip = r.runtime().safety().trip();
  EXPECT_EQ(trip.reason, app::TripReason::kBusOff) << app::TripReasonName(trip.reason);
  EXPECT_EQ(trip.index, 1);
  EXPECT_EQ(trip.cycle, fault_cycle);
  EXPECT_TRUE(AllDamping(r.last_commands())) << "latched: never resumes by itself";
  ExpectFinitePlant(r);
}

TEST(SimSafety, ImuSendingNaNWhileWalkingEndsWholeBodyControlWithin50Ticks) {
  // The walk starts at 1.8 s, its first touchdown is at about 4.5 s.
  const SimOptions o = Parsed({"--scenario", "walk", "--walk-speed", "0.4", "--duration", "5.6", "--quiet",
                               "--fault", "t=5,kind=sensor_nan,target=imu"});
  LockstepRunner r;
  std::string error;
  ASSERT_TRUE(r.Init(o, &error)) << error;
  double left_balance_t = -1.0;
  std::uint32_t steps_at_fault = 0;
  while (!r.finished()) {
    r.Tick();
    if (r.time_s() < 5.0) steps_at_fault = r.controller().walking().gait().counters().steps;
    if (left_balance_t < 0.0 && r.time_s() > 2.0 && r.controller().mode() != controller::ControllerMode::kBalance) {
      left_balance_t = r.time_s();
    }
  }
  ASSERT_GE(steps_at_fault, 1u) << "not walking when the fault came: the test cannot check the walk";
  ASSERT_GT(left_balance_t, 0.0) << "the controller kept walking on a NaN IMU";
  EXPECT_GE(left_balance_t, 5.0);
  EXPECT_LT(left_balance_t, 5.0 + 0.05) << "within 50 ticks";
  ExpectFinitePlant(r);
}

TEST(SimSafety, SilentArmActuatorWhileReachingTripsAsStaleWithinItsLimit) {
  const SimOptions o = Parsed({"--scenario", "reach", "--hand", "left", "--target", "0.45,0.25,1.0",
                               "--duration", "3.5", "--quiet", "--fault", "t=2.5,kind=silent,target=l_arm_elx"});
  LockstepRunner r;
  std::string error;
  ASSERT_TRUE(r.Init(o, &error)) << error;
  bool reaching_at_fault = false;
  while (!r.finished()) {
    if (r.runtime().cycle() == 2499) {
      reaching_at_fault = r.controller().manipulation().status().mode == manipulation::ManipulationMode::kHands;
    }
    r.Tick();
  }
  EXPECT_TRUE(reaching_at_fault) << "the hand was not moving when the fault came";
  const app::TripInfo& trip = r.runtime().safety().trip();
  ASSERT_EQ(trip.reason, app::TripReason::kStaleActuator) << app::TripReasonName(trip.reason);
  EXPECT_EQ(trip.index, FirmwareJoint(r, "l_arm_elx"));
  const std::uint64_t silent_cycle = 2500;  // stale_cycles = 5 in the configuration
  EXPECT_GT(trip.cycle, silent_cycle + 5);
  EXPECT_LE(trip.cycle, silent_cycle + 8);
  EXPECT_TRUE(AllDamping(r.last_commands()));
  ExpectFinitePlant(r);
}

TEST(SimSafety, FaultTargetsAreCheckedAgainstTheConfigurationAtStart) {
  for (const char* spec : {"t=1,kind=bus_off,target=tail", "t=1,kind=silent,target=l_leg_tail",
                           "t=1,kind=sensor_nan,target=l_leg_kny"}) {
    const SimOptions o = Parsed({"--scenario", "stand", "--duration", "1", "--quiet", "--fault", spec});
    LockstepRunner r;
    std::string error;
    EXPECT_FALSE(r.Init(o, &error)) << spec;
    EXPECT_TRUE(r.init_usage_error()) << spec;
    EXPECT_NE(error.find("--fault"), std::string::npos) << error;
  }
  const SimOptions o = Parsed({"--duration", "1", "--quiet", "--fault", "t=1,kind=corrupt,target=r_foot_ft,rate=0.1"});
  LockstepRunner r;
  std::string error;
  EXPECT_TRUE(r.Init(o, &error)) << error;
}

TEST(SimSafety, QuietStandingNeverStopsOrTrips) {
  const SimOptions o = Parsed({"--scenario", "stand", "--duration", "4", "--quiet"});
  LockstepRunner r;
  std::string error;
  ASSERT_TRUE(r.Init(o, &error)) << error;
  while (!r.finished()) r.Tick();
  EXPECT_EQ(r.controller().mode(), controller::ControllerMode::kBalance);
  EXPECT_FALSE(r.runtime().safety().tripped());
  const Verdict v = JudgeRun(o, r.stats());
  EXPECT_EQ(v.outcome, Outcome::kStanding) << v.text;
  EXPECT_EQ(v.exit_status, 0);
}

// Stuck sensors (`--fault kind=sensor_stuck`: the last sample repeated with its sequence
// advancing): a stuck IMU while standing takes the controller to the hold posture, which keeps
// standing; a stuck foot F/T while walking stops the walk (the step in progress and a closing step
// on the blind foot) and the robot stands, refusing new walks.
TEST(SimStuckSensor, StuckImuWhileStandingEndsWholeBodyControlAndTheRobotKeepsStanding) {
  const SimOptions o = Parsed({"--scenario", "stand", "--duration", "4.5", "--quiet", "--fault",
                               "t=2.5,kind=sensor_stuck,target=imu"});
  LockstepRunner r;
  std::string error;
  ASSERT_TRUE(r.Init(o, &error)) << error;
  while (!r.finished()) r.Tick();
  const controller::ControllerStats& cs = r.controller().stats();
  const estimation::EstimatorHealth& h = r.controller().estimate().health;
  ASSERT_EQ(r.controller().mode(), controller::ControllerMode::kFallback) << "never resumes by itself";
  EXPECT_EQ(cs.fallback_reason, controller::FallbackReason::kEstimatorInvalid);
  // Detection waits for the pelvis to turn 0.02 rad against the soles (0.7 s after the fault in
  // the run this was written against), then max_estimator_invalid_ticks (20) more.
  EXPECT_GT(cs.fallback_t_s, 2.5 + 0.02);
  EXPECT_LT(cs.fallback_t_s, 2.5 + 1.2);
  EXPECT_GT(h.frozen_imu_samples, 0u);
  EXPECT_EQ(h.frozen_foot_samples, 0u);
  const Verdict v = JudgeRun(o, r.stats());
  EXPECT_EQ(v.outcome, Outcome::kStanding) << v.text;
}

TEST(SimStuckSensor, StuckFootSensorWhileWalkingStopsTheWalkAndTheRobotStands) {
  // The walk starts at 1.8 s; at 5 s the right foot carries the robot while the left swings.
  const SimOptions o = Parsed({"--scenario", "walk", "--walk-speed", "0.4", "--duration", "8", "--quiet",
                               "--fault", "t=5,kind=sensor_stuck,target=r_foot_ft"});
  LockstepRunner r;
  std::string error;
  ASSERT_TRUE(r.Init(o, &error)) << error;
  std::uint32_t steps_at_fault = 0;
  while (!r.finished()) {
    r.Tick();
    if (r.time_s() < 5.0) steps_at_fault = r.controller().walking().gait().counters().steps;
  }
  ASSERT_GE(steps_at_fault, 1u) << "not walking when the fault came: the test cannot check the walk";
  const controller::ControllerStats& cs = r.controller().stats();
  // Frozen once the left foot's landing moved its load by 300 N (0.59 s after the fault in the run
  // this was written against), then max_estimator_invalid_ticks more.
  EXPECT_GT(cs.foot_sensor_stop_t_s, 5.0);
  EXPECT_LT(cs.foot_sensor_stop_t_s, 6.0);
  EXPECT_GT(r.controller().estimate().health.frozen_foot_samples, 0u);
  EXPECT_EQ(cs.stop_reason, controller::FallReason::kNone) << controller::FallReasonName(cs.stop_reason);
  EXPECT_EQ(r.controller().mode(), controller::ControllerMode::kBalance) << "whole-body standing goes on";
  EXPECT_EQ(r.controller().walking().mode(), walking::WalkMode::kStanding);
  // Upright at the end (the stand judge calls a walk that left its start "drifted"; falling is not).
  const Verdict v = JudgeRun(o, r.stats());
  EXPECT_NE(v.outcome, Outcome::kFell) << v.text;
  EXPECT_GT(r.world().LinkPose(r.robot().root_link()).translation().z(), 0.8);
  // A new walk is refused; a stand is not.
  walking::MotionCommand walk;
  walk.kind = walking::MotionKind::kWalkVelocity;
  walk.velocity.vx_mps = 0.2;
  walking::CommandCheck check;
  EXPECT_EQ(r.mutable_controller()->SetMotionCommand(walk, &check), Status::kNotReady);
  walking::MotionCommand stand;
  stand.kind = walking::MotionKind::kStand;
  EXPECT_EQ(r.mutable_controller()->SetMotionCommand(stand, &check), Status::kOk);
}

}  // namespace
}  // namespace fw::sim
