// run_verdict_test.cc: the run verdict from the plant's ground truth: standing only when the
// pelvis stayed up, on the ground, upright and near its start; fell, left the ground and
// drifted each give exit status 1; the terrain space floats.
#include "sim_host/run_verdict.h"

#include <gtest/gtest.h>

namespace fw::sim {
namespace {

RunStats Standing() {
  RunStats s;
  s.pelvis_z_start_m = s.pelvis_z_min_m = s.pelvis_z_max_m = s.pelvis_z_final_m = 0.9;
  return s;
}

TEST(RunVerdict, StandingNeedsUpOnTheGroundUprightAndNearTheStart) {
  SimOptions o;
  RunStats s = Standing();
  EXPECT_EQ(JudgeRun(o, s).outcome, Outcome::kStanding);
  EXPECT_EQ(JudgeRun(o, s).exit_status, 0);
  s.pelvis_z_min_m = 0.17;  // lay on the floor, then?
  EXPECT_EQ(JudgeRun(o, s).outcome, Outcome::kFell);
  EXPECT_EQ(JudgeRun(o, s).exit_status, 1);
  s = Standing();
  s.pelvis_z_max_m = 9669615.0;  // pushed 9,670 km up (the reliability probe's case)
  EXPECT_EQ(JudgeRun(o, s).outcome, Outcome::kLeftTheGround);
  s = Standing();
  s.pelvis_z_final_m = 45.0;  // floating up under negative gravity
  s.pelvis_z_max_m = 45.0;
  EXPECT_EQ(JudgeRun(o, s).outcome, Outcome::kLeftTheGround);
  s = Standing();
  s.pelvis_tilt_final_rad = 1.4;  // on its side, pelvis still high on a block
  EXPECT_EQ(JudgeRun(o, s).outcome, Outcome::kFell);
  s = Standing();
  s.pelvis_xy_final_m = Vec2(0.8, 0.0);
  EXPECT_EQ(JudgeRun(o, s).outcome, Outcome::kDrifted);
  EXPECT_NE(JudgeRun(o, s).text.find("0.80 m"), std::string::npos) << JudgeRun(o, s).text;
  o.terrain = "space";
  EXPECT_EQ(JudgeRun(o, s).outcome, Outcome::kFloating);
  EXPECT_EQ(JudgeRun(o, s).exit_status, 0);
}

}  // namespace
}  // namespace fw::sim
