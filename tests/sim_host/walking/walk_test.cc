// walk_test.cc: short closed-loop walks for `make test` (about a minute): 3 m at 0.4 m/s with
// 0.8 s steps ending in a stand, a footstep list placed within 2 cm, bad commands (rejected,
// saturated, nothing half-executed), bit-identical repeats and the replay of a walk recording.
// Physical outcomes from the plant's ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>
#include <unistd.h>

#include "firmware/app/replay_loop.h"
#include "firmware/walking/footstep_generator.h"
#include "tests/sim_host/walking/walk_run.h"

namespace fw::sim::walk_test {
namespace {

std::string TempFile(const char* text) {
  char path[] = "/tmp/walk_test_XXXXXX";
  const int fd = mkstemp(path);
  if (fd < 0) return "";
  close(fd);
  std::ofstream(path) << text;
  return path;
}

TEST(Walk, ThreeMetresAtPointFourMetresPerSecondThenStands) {
  SimOptions o = WalkOptions(13.0);
  o.walk.speed_mps = 0.4;
  o.walk.distance_m = 3.0;
  WalkRecord rec;
  std::string error;
  ASSERT_TRUE(RunWalk(o, &rec, &error)) << error;
  PrintFigures("walk 3 m", rec);
  ExpectHealthyWalk(rec);
  EXPECT_EQ(rec.final_walk_mode, walking::WalkMode::kStanding) << "stopped after the distance";
  EXPECT_GE(rec.figures.steps, 9u);
  EXPECT_NEAR(rec.figures.distance_m, 3.0, 0.15) << "m, pelvis travel (plant)";
  EXPECT_NEAR(rec.figures.average_speed_mps, 0.4, 0.06);
  EXPECT_LT(rec.figures.com_tracking_rms_m, 0.025);
  EXPECT_LT(rec.figures.estimator_drift_m, 0.04);
  EXPECT_EQ(rec.figures.pauses, 0u);
  // Standing at the end: feet side by side, the CoM between them.
  const Vec3 d = rec.final_sole[0] - rec.final_sole[1];
  EXPECT_LT(std::fabs(d.x()), 0.05) << "m, feet side by side";
  EXPECT_GT(d.y(), 0.15) << "m, left foot left of the right";
  const Vec2 mid = 0.5 * (rec.final_sole[0] + rec.final_sole[1]).head<2>();
  EXPECT_LT((rec.final_com.head<2>() - mid).norm(), 0.04) << "m, CoM over the feet";
}

TEST(Walk, FootstepListIsPlacedWithinTwoCentimetres) {
  const std::string path = TempFile(
      "# x y z yaw side [duration]\n"
      "0.25  0.11 0 0 left\n"
      "0.50 -0.11 0 0 right\n"
      "0.75  0.11 0 0 left\n"
      "1.00 -0.11 0 0 right  0.9\n"
      "1.25  0.11 0 0 left\n"
      "1.25 -0.11 0 0 right\n");
  ASSERT_FALSE(path.empty());
  SimOptions o = WalkOptions(10.0);
  o.walk.footsteps_path = path;
  WalkRecord rec;
  std::string error;
  const bool ok = RunWalk(o, &rec, &error);
  std::remove(path.c_str());
  ASSERT_TRUE(ok) << error;
  PrintFigures("footstep list", rec);
  ExpectHealthyWalk(rec);
  EXPECT_EQ(rec.figures.steps, 6u);
  EXPECT_LT(rec.figures.max_placement_error_m, 0.02) << "m, every sole within 2 cm of its footstep";
  EXPECT_EQ(rec.final_walk_mode, walking::WalkMode::kStanding);
  EXPECT_NEAR(rec.final_sole[0].x() - rec.world_offset.x(), 1.25, 0.02);
  EXPECT_NEAR(rec.final_sole[1].x() - rec.world_offset.x(), 1.25, 0.02);
}

TEST(Walk, BadCommandsAreRejectedOrSaturatedAndNothingRunsHalfValidated) {
  SimOptions o = WalkOptions(4.5);
  o.walk.command_t_s = 1e6;  // the scenario sends nothing; the hook below does
  int stage = 0;
  walking::CommandCheck nan_check, list_check, sat_check;
  Status nan_status = Status::kOk, list_status = Status::kOk, sat_status = Status::kNotReady;
  walking::MotionKind kind_after_rejects = walking::MotionKind::kWalkVelocity;
  WalkRecord rec;
  std::string error;
  ASSERT_TRUE(RunWalk(o, &rec, &error, [&](LockstepRunner& r) {
    controller::Controller& c = *r.mutable_controller();
    if (stage != 0 || c.mode() != controller::ControllerMode::kBalance) return;
    walking::MotionCommand cmd;
    cmd.kind = walking::MotionKind::kWalkVelocity;
    cmd.velocity.vx_mps = std::numeric_limits<double>::quiet_NaN();
    nan_status = c.SetMotionCommand(cmd, &nan_check);
    if (nan_status == Status::kNotReady) return;  // behaviour not started yet
    walking::MotionCommand list;
    list.kind = walking::MotionKind::kWalkFootsteps;
    (void)list.footsteps.PushBack(walking::FootstepTarget{walking::FootPose{Vec3(0.3, 0.11, 0), 0}, walking::FootSide::kLeft, 0});
    (void)list.footsteps.PushBack(walking::FootstepTarget{walking::FootPose{Vec3(0.6, 0.11, 0), 0}, walking::FootSide::kLeft, 0});
    list_status = c.SetMotionCommand(list, &list_check);
    kind_after_rejects = c.walking().command().kind;
    walking::MotionCommand fast;
    fast.kind = walking::MotionKind::kWalkVelocity;
    fast.velocity = walking::VelocityCommand{5.0, -2.0, 0.0, 0.1};
    sat_status = c.SetMotionCommand(fast, &sat_check);
    // Stand again before the behaviour acts on it: the robot must not move.
    walking::MotionCommand stand;
    stand.kind = walking::MotionKind::kStand;
    walking::CommandCheck stand_check;
    (void)c.SetMotionCommand(stand, &stand_check);
    stage = 1;
  })) << error;
  ASSERT_EQ(stage, 1);
  EXPECT_EQ(nan_status, Status::kInvalidInput);
  EXPECT_EQ(nan_check.error, walking::CommandError::kNonFinite);
  EXPECT_EQ(list_status, Status::kInvalidInput);
  EXPECT_EQ(list_check.error, walking::CommandError::kSameSideTwice);
  EXPECT_EQ(list_check.error_index, 1);
  EXPECT_EQ(kind_after_rejects, walking::MotionKind::kNone) << "rejected commands change nothing";
  EXPECT_EQ(sat_status, Status::kOk);
  EXPECT_EQ(sat_check.saturated, walking::kSatForwardSpeed | walking::kSatLateralSpeed | walking::kSatStepTime);
  EXPECT_EQ(rec.walking.commands_rejected, 2u);
  EXPECT_EQ(rec.walking.saturated_commands, 1u);
  EXPECT_EQ(rec.walking.saturated_values, 3u);
  EXPECT_EQ(rec.gait.steps, 0u) << "the robot kept standing";
  EXPECT_FALSE(rec.figures.fell);
  EXPECT_EQ(rec.walking.walks, 0u);
}

// The LIPM planner (thesis 5.2.3) with the DDP value function in the ID QP (Eq. 3.22, weight
// 100: measured 10.4 mm CoM RMS on 3 m against 13.1 mm without it).
TEST(Walk, LipmPlanWithTheValueFunctionTermWalksTwoMetres) {
  SimOptions o = WalkOptions(11.0);
  o.walk.speed_mps = 0.4;
  o.walk.distance_m = 2.0;
  o.walk.planner = "lipm";
  o.walk.value_weight = 100.0;
  WalkRecord rec;
  std::string error;
  ASSERT_TRUE(RunWalk(o, &rec, &error)) << error;
  PrintFigures("lipm + value function", rec);
  ExpectHealthyWalk(rec);
  EXPECT_NEAR(rec.figures.distance_m, 2.0, 0.15);
  EXPECT_LT(rec.figures.com_tracking_rms_m, 0.02);
  EXPECT_EQ(rec.final_walk_mode, walking::WalkMode::kStanding);
}

// Two runs give the same bits, and the controller alone replays the run's recording (variant
// walk=0.3 in its header; the deferred planner run after each Step by the replay loop as by the
// robot runtime) bit for bit.
TEST(Walk, RepeatsBitForBitAndReplaysItsRecording) {
  SimOptions o = WalkOptions(5.0);
  o.walk.speed_mps = 0.3;
  WalkRecord a, b;
  std::string error;
  const std::string rec_path = TempFile("");
  ASSERT_FALSE(rec_path.empty());
  SimOptions recorded = o;
  recorded.record_path = rec_path;
  ASSERT_TRUE(RunWalk(recorded, &a, &error)) << error;
  ASSERT_TRUE(RunWalk(o, &b, &error)) << error;
  {
    static controller::Controller replayed;  // large: static
    static app::ReplayLoop loop;
    controller::ControllerVariant v;
    ASSERT_EQ(app::ReadRecordingVariant(rec_path.c_str(), &v), Status::kOk);
    EXPECT_EQ(v.walk_speed_mps, 0.3);
    ASSERT_EQ(app::ConfigureFromRecording(rec_path.c_str(), &replayed), Status::kOk);
    ASSERT_EQ(loop.Run(rec_path.c_str(), nullptr, &replayed, app::ReplayOptions{}, nullptr), Status::kOk);
    EXPECT_GT(loop.stats().recorded_compared, 3000u);
    EXPECT_EQ(loop.stats().recorded_mismatches, 0u) << "first at tick " << loop.stats().first_mismatch_tick;
    EXPECT_EQ(replayed.walking().gait().counters().steps, a.gait.steps);
    EXPECT_GT(replayed.walking().planner().stats().published, 1u);
  }
  std::remove(rec_path.c_str());
  // Options the variant cannot describe are refused for a recording, naming the reason.
  SimOptions sideways = recorded;
  sideways.walk.lateral_mps = 0.1;
  LockstepRunner r;
  EXPECT_FALSE(r.Init(sideways, &error));
  EXPECT_NE(error.find("--walk-speed V (>= 0) alone"), std::string::npos) << error;
  EXPECT_GT(a.figures.steps, 1u);
  EXPECT_EQ(a.figures.steps, b.figures.steps);
  for (int f = 0; f < 2; ++f) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(a.final_sole[static_cast<std::size_t>(f)][k], b.final_sole[static_cast<std::size_t>(f)][k]);
  }
  for (int k = 0; k < 3; ++k) EXPECT_EQ(a.final_com[k], b.final_com[k]);
  EXPECT_EQ(a.figures.com_tracking_rms_m, b.figures.com_tracking_rms_m);
}

}  // namespace
}  // namespace fw::sim::walk_test
