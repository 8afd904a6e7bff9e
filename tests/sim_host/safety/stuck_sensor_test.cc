// stuck_sensor_test.cc: stuck sensors given as `sim --fault kind=sensor_stuck` (the last sample
// repeated with its sequence advancing) are detected through the simulated wire and end in the
// safe reaction: a stuck IMU while standing takes the controller out of whole-body control into
// the hold posture, which keeps standing; a stuck foot F/T while walking stops the walk (the step
// in progress and a closing step on the blind foot) and the robot stands, refusing new walks.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "firmware/controller/controller.h"
#include "sim_host/lockstep_runner.h"
#include "sim_host/run_verdict.h"
#include "sim_host/sim_options.h"

namespace fw::sim {
namespace {

SimOptions Parsed(std::vector<const char*> args) {
  args.insert(args.begin(), "sim");
  SimOptions o;
  std::string error, help;
  EXPECT_EQ(ParseSimArgs(static_cast<int>(args.size()), args.data(), &o, &error, &help), 0) << error;
  return o;
}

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
