// walk_long_test.cc: the long walking runs of issue 14 (`make walk-tests`; skipped in `make test`,
// which has the short versions): 20 m at 0.4 m/s with 0.8 s steps, a 90-degree turn in place, a
// quarter of a 2 m radius arc, sidestepping 2 m at 0.2 m/s both ways, 10 m at 0.6 m/s with 0.7 s
// steps. Each prints its figures (firmware/walking/README.md records them).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "firmware/walking/footstep_generator.h"
#include "tests/sim_host/walking/walk_run.h"

namespace fw::sim::walk_test {
namespace {

bool LongRunsEnabled() { return std::getenv("FW_WALK_LONG") != nullptr; }

#define SKIP_UNLESS_LONG() \
  if (!LongRunsEnabled()) GTEST_SKIP() << "long walking run: make walk-tests (FW_WALK_LONG=1)"

TEST(WalkLong, TwentyMetresAtPointFourWithPointEightSecondSteps) {
  SKIP_UNLESS_LONG();
  SimOptions o = WalkOptions(58.0);
  o.walk.speed_mps = 0.4;
  o.walk.step_time_s = 0.8;
  o.walk.distance_m = 20.0;
  WalkRecord rec;
  std::string error;
  ASSERT_TRUE(RunWalk(o, &rec, &error)) << error;
  PrintFigures("20 m at 0.4 m/s", rec);
  ExpectHealthyWalk(rec);
  EXPECT_EQ(rec.final_walk_mode, walking::WalkMode::kStanding);
  EXPECT_GT(rec.figures.distance_m, 19.5);
  EXPECT_LT(rec.figures.estimator_drift_m, 0.01 * rec.figures.distance_m) << "m: drift below 1 % of the distance";
  EXPECT_LT(rec.figures.com_tracking_rms_m, 0.025);
  EXPECT_EQ(rec.figures.pauses, 0u);
}

TEST(WalkLong, TwentyMetresWithTheValueFunctionTerm) {
  SKIP_UNLESS_LONG();
  SimOptions o = WalkOptions(58.0);
  o.walk.distance_m = 20.0;
  o.walk.value_weight = 100.0;
  WalkRecord rec;
  std::string error;
  ASSERT_TRUE(RunWalk(o, &rec, &error)) << error;
  PrintFigures("20 m, value function w_V 100", rec);
  ExpectHealthyWalk(rec);
  EXPECT_GT(rec.figures.distance_m, 19.5);
  EXPECT_LT(rec.figures.com_tracking_rms_m, 0.02);
}

TEST(WalkLong, NinetyDegreeTurnInPlace) {
  SKIP_UNLESS_LONG();
  // Eight steps of the generator at pi/2 / 8 per step, then a closing step: a footstep list
  // (checked again by the firmware).
  walking::GeneratorInput g;
  g.velocity = walking::VelocityCommand{0.0, 0.0, M_PI / 2 / 8 / 0.8, 0.8};
  g.left = walking::FootPose{Vec3(0.0, 0.11, 0.0), 0.0};
  g.right = walking::FootPose{Vec3(0.0, -0.11, 0.0), 0.0};
  g.first_swing = walking::FootSide::kLeft;
  g.count = 9;
  g.close_after = true;
  walking::GeneratorOutput gen;
  walking::CommandCheck check;
  ASSERT_EQ(walking::GenerateFootsteps(g, walking::WalkLimits{}, &gen, &check), Status::kOk);
  SimOptions o = WalkOptions(13.0);
  o.walk.command_t_s = 1e6;
  bool sent = false;
  WalkRecord rec;
  std::string error;
  ASSERT_TRUE(RunWalk(o, &rec, &error, [&](LockstepRunner& r) {
    if (sent || r.controller().mode() != controller::ControllerMode::kBalance) return;
    walking::MotionCommand cmd;
    cmd.kind = walking::MotionKind::kWalkFootsteps;
    cmd.footsteps = gen.steps;
    walking::CommandCheck c;
    sent = Ok(r.mutable_controller()->SetMotionCommand(cmd, &c));
  })) << error;
  PrintFigures("turn 90 deg in place", rec);
  ExpectHealthyWalk(rec);
  std::printf("[ turn 90 deg in place ] final heading %.1f deg\n", rec.final_yaw_rad * 180.0 / M_PI);
  EXPECT_NEAR(rec.final_yaw_rad, M_PI / 2, 5.0 * M_PI / 180.0);
  EXPECT_LT(rec.figures.distance_m, 0.1) << "m: in place";
  EXPECT_EQ(rec.final_walk_mode, walking::WalkMode::kStanding);
}

TEST(WalkLong, QuarterOfATwoMetreRadiusArc) {
  SKIP_UNLESS_LONG();
  SimOptions o = WalkOptions(17.0);
  o.walk.speed_mps = 0.3;
  o.walk.turn_radps = 0.15;   // radius 2 m
  o.walk.distance_m = M_PI;   // a quarter circle
  WalkRecord rec;
  std::string error;
  ASSERT_TRUE(RunWalk(o, &rec, &error)) << error;
  PrintFigures("2 m arc", rec);
  ExpectHealthyWalk(rec);
  const Vec2 com = rec.final_com.head<2>() - rec.world_offset;
  std::printf("[ 2 m arc ] final heading %.1f deg, CoM at (%.2f, %.2f) m (ideal (2, 2))\n",
              rec.final_yaw_rad * 180.0 / M_PI, com.x(), com.y());
  EXPECT_NEAR(rec.final_yaw_rad, M_PI / 2, 10.0 * M_PI / 180.0);
  EXPECT_LT((com - Vec2(2.0, 2.0)).norm(), 0.3) << "m from the arc's end";
}

TEST(WalkLong, SidestepsTwoMetresAtPointTwoBothWays) {
  SKIP_UNLESS_LONG();
  for (double vy : {0.2, -0.2}) {
    SimOptions o = WalkOptions(16.0);
    o.walk.speed_mps = 0.0;
    o.walk.lateral_mps = vy;
    o.walk.distance_m = 2.0;
    WalkRecord rec;
    std::string error;
    ASSERT_TRUE(RunWalk(o, &rec, &error)) << error;
    PrintFigures(vy > 0 ? "sidestep left" : "sidestep right", rec);
    ExpectHealthyWalk(rec);
    const Vec2 com = rec.final_com.head<2>() - rec.world_offset;
    EXPECT_NEAR(com.y(), 2.0 * (vy > 0 ? 1 : -1), 0.15) << "m";
    EXPECT_LT(std::fabs(com.x()), 0.15) << "m";
    EXPECT_LT(std::fabs(rec.final_yaw_rad), 5.0 * M_PI / 180.0);
    EXPECT_EQ(rec.final_walk_mode, walking::WalkMode::kStanding);
  }
}

TEST(WalkLong, TenMetresAtPointSixWithPointSevenSecondSteps) {
  SKIP_UNLESS_LONG();
  SimOptions o = WalkOptions(24.0);
  o.walk.speed_mps = 0.6;
  o.walk.step_time_s = 0.7;
  o.walk.distance_m = 10.0;
  WalkRecord rec;
  std::string error;
  ASSERT_TRUE(RunWalk(o, &rec, &error)) << error;
  PrintFigures("10 m at 0.6 m/s", rec);
  ExpectHealthyWalk(rec);
  EXPECT_GT(rec.figures.distance_m, 9.7);
  EXPECT_EQ(rec.final_walk_mode, walking::WalkMode::kStanding);
}

}  // namespace
}  // namespace fw::sim::walk_test
