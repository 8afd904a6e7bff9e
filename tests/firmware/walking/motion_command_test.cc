// motion_command_test.cc: velocity and footstep-list commands: malformed input is rejected with
// a status and changes nothing; values beyond the limits are saturated and counted; the feet
// never cross or touch.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/walking/motion_command.h"

namespace fw::walking {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

FootPose Pose(double x, double y, double yaw = 0.0, double z = 0.0) { return FootPose{Vec3(x, y, z), yaw}; }
FootstepTarget Step(FootSide side, double x, double y, double yaw = 0.0, double z = 0.0, double dur = 0.0) {
  return FootstepTarget{Pose(x, y, yaw, z), side, dur};
}

// Smallest gap between the two sole rectangles along the stance foot's lateral axis: the corners
// of `swing` relative to `stance` (positive: separated by that much).
double LateralGap(const FootPose& stance, const FootPose& swing, FootSide swing_side, const WalkLimits& l) {
  const FootPose rel = Relative(stance, swing);
  double worst = 1e9;
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) {
      const Vec2 corner = rel.pos_m.head<2>() + Rot2(rel.yaw_rad) * Vec2(sx * l.sole_half_length_m, sy * l.sole_half_width_m);
      worst = std::fmin(worst, LateralSign(swing_side) * corner.y() - l.sole_half_width_m);
    }
  }
  return worst;
}

TEST(VelocityCommand, WithinLimitsPassesUnchanged) {
  WalkLimits l;
  VelocityCommand in{0.4, 0.1, 0.2, 0.8}, out;
  CommandCheck c;
  ASSERT_EQ(CheckVelocityCommand(in, l, 0.8, &out, &c), Status::kOk);
  EXPECT_EQ(c.saturated, 0u);
  EXPECT_EQ(c.saturated_values, 0);
  EXPECT_EQ(out.vx_mps, 0.4);
  EXPECT_EQ(out.vy_mps, 0.1);
  EXPECT_EQ(out.wz_radps, 0.2);
  EXPECT_EQ(out.step_time_s, 0.8);
}

TEST(VelocityCommand, ZeroStepTimeMeansTheDefault) {
  VelocityCommand out;
  CommandCheck c;
  ASSERT_EQ(CheckVelocityCommand(VelocityCommand{0.2, 0, 0, 0.0}, WalkLimits{}, 0.7, &out, &c), Status::kOk);
  EXPECT_EQ(out.step_time_s, 0.7);
}

TEST(VelocityCommand, BeyondTheLimitsIsSaturatedAndCounted) {
  WalkLimits l;
  VelocityCommand out;
  CommandCheck c;
  ASSERT_EQ(CheckVelocityCommand(VelocityCommand{5.0, -2.0, 3.0, 0.1}, l, 0.8, &out, &c), Status::kOk);
  EXPECT_EQ(out.vx_mps, l.max_forward_mps);
  EXPECT_EQ(out.vy_mps, -l.max_lateral_mps);
  EXPECT_EQ(out.wz_radps, l.max_turn_radps);
  EXPECT_EQ(out.step_time_s, l.min_step_time_s);
  EXPECT_EQ(c.saturated, kSatForwardSpeed | kSatLateralSpeed | kSatTurnRate | kSatStepTime);
  EXPECT_EQ(c.saturated_values, 4);
  ASSERT_EQ(CheckVelocityCommand(VelocityCommand{-1.0, 0, 0, 9.0}, l, 0.8, &out, &c), Status::kOk);
  EXPECT_EQ(out.vx_mps, -l.max_backward_mps);
  EXPECT_EQ(out.step_time_s, l.max_step_time_s);
  char text[128];
  FormatSaturation(c.saturated, text, sizeof text);
  EXPECT_STREQ(text, "forward_speed,step_time");
}

TEST(VelocityCommand, NonFiniteOrNegativeTimeIsRejectedAndChangesNothing) {
  WalkLimits l;
  const VelocityCommand before{0.3, 0.0, 0.0, 0.8};
  for (const VelocityCommand& bad : {VelocityCommand{kNan, 0, 0, 0}, VelocityCommand{0, kInf, 0, 0},
                                     VelocityCommand{0, 0, -kInf, 0}, VelocityCommand{0, 0, 0, kNan},
                                     VelocityCommand{0.1, 0, 0, -0.5}}) {
    VelocityCommand out = before;
    CommandCheck c;
    EXPECT_EQ(CheckVelocityCommand(bad, l, 0.8, &out, &c), Status::kInvalidInput);
    EXPECT_NE(c.error, CommandError::kNone);
    EXPECT_EQ(out.vx_mps, before.vx_mps);
    EXPECT_EQ(out.step_time_s, before.step_time_s);
  }
  WalkLimits broken = l;
  broken.max_forward_mps = kNan;
  VelocityCommand out;
  CommandCheck c;
  EXPECT_EQ(CheckVelocityCommand(VelocityCommand{}, broken, 0.8, &out, &c), Status::kInvalidInput);
  EXPECT_EQ(c.error, CommandError::kBadLimits);
}

TEST(SaturateStep, ReachHeightAndYawAreBoxedInTheStanceFrame) {
  WalkLimits l;
  CommandCheck c;
  // Stance right foot heading 90 degrees left: its forward is world +y.
  const FootPose stance = Pose(1.0, 2.0, M_PI / 2);
  const FootPose far = Compose(stance, Pose(3.0, 0.25, 1.5, 0.6));
  const FootPose s = SaturateStep(stance, FootSide::kLeft, far, l, &c);
  const FootPose rel = Relative(stance, s);
  EXPECT_NEAR(rel.pos_m.x(), l.max_step_forward_m, 1e-12);
  EXPECT_NEAR(rel.pos_m.y(), 0.25, 1e-12);
  EXPECT_NEAR(rel.pos_m.z(), l.max_step_up_m, 1e-12);
  EXPECT_NEAR(rel.yaw_rad, l.max_yaw_outward_rad, 1e-12);
  EXPECT_EQ(c.saturated, kSatStepForward | kSatStepHeight | kSatStepYaw);
  // A right foot turned inward (towards the left stance foot: positive yaw) is limited to the
  // inward range.
  CommandCheck c2;
  const FootPose r = SaturateStep(Pose(0, 0), FootSide::kRight, Pose(-1.0, -0.3, 0.6, -0.5), l, &c2);
  EXPECT_NEAR(r.yaw_rad, l.max_yaw_inward_rad, 1e-12);
  EXPECT_NEAR(r.pos_m.x(), -l.max_step_backward_m, 1e-12);
  EXPECT_NEAR(r.pos_m.z(), -l.max_step_down_m, 1e-12);
}

TEST(SaturateStep, CrossingOrTouchingFeetArePushedApart) {
  WalkLimits l;
  for (double yaw : {-0.2, 0.0, 0.3, 0.5}) {
    for (double y : {-0.3, -0.05, 0.0, 0.1, 0.15}) {
      CommandCheck c;
      const FootPose stance = Pose(0.2, -0.1, 0.3);
      const FootPose want = Compose(stance, Pose(0.05, y, yaw));
      const FootPose s = SaturateStep(stance, FootSide::kLeft, want, l, &c);
      EXPECT_GE(LateralGap(stance, s, FootSide::kLeft, l), l.collision_margin_m - 1e-9) << "y " << y << " yaw " << yaw;
      const FootPose rel = Relative(stance, s);
      EXPECT_GT(rel.pos_m.y(), 0.0) << "the left foot stays left of the right";
      if (y < 0.15) {
        EXPECT_TRUE(c.saturated & kSatCollision) << y;
      }
    }
  }
  CommandCheck c;
  const FootPose wide = SaturateStep(Pose(0, 0), FootSide::kRight, Pose(0, -1.0), l, &c);
  EXPECT_NEAR(wide.pos_m.y(), -l.max_step_width_m, 1e-12);
  EXPECT_EQ(c.saturated, kSatStepWidth);
}

TEST(FootstepList, AReachableListPassesUnchanged) {
  WalkLimits l;
  FootstepList in, out;
  (void)in.PushBack(Step(FootSide::kLeft, 0.3, 0.11));
  (void)in.PushBack(Step(FootSide::kRight, 0.6, -0.11, 0.0, 0.0, 1.0));
  (void)in.PushBack(Step(FootSide::kLeft, 0.6, 0.11));
  CommandCheck c;
  ASSERT_EQ(CheckFootstepList(in, Pose(0, 0.11), Pose(0, -0.11), l, 0.8, &out, &c), Status::kOk);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(c.saturated_values, 0);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(out[i].pose.pos_m, in[i].pose.pos_m);
  EXPECT_EQ(out[0].duration_s, 0.8);
  EXPECT_EQ(out[1].duration_s, 1.0);
}

TEST(FootstepList, AnUnreachableListIsSaturatedStepByStepAndCounted) {
  WalkLimits l;
  FootstepList in, out;
  (void)in.PushBack(Step(FootSide::kRight, 5.0, -0.11));   // 5 m ahead
  (void)in.PushBack(Step(FootSide::kLeft, 5.0, -0.5));     // crossing over
  (void)in.PushBack(Step(FootSide::kRight, 5.0, -0.11, 0.0, 0.0, 0.1));  // too fast
  CommandCheck c;
  ASSERT_EQ(CheckFootstepList(in, Pose(0, 0.11), Pose(0, -0.11), l, 0.8, &out, &c), Status::kOk);
  EXPECT_NEAR(out[0].pose.pos_m.x(), l.max_step_forward_m, 1e-12);
  EXPECT_NEAR(out[1].pose.pos_m.x(), 2 * l.max_step_forward_m, 1e-12);  // from the saturated step
  EXPECT_GT(out[1].pose.pos_m.y(), out[0].pose.pos_m.y());              // left stays left
  EXPECT_EQ(out[2].duration_s, l.min_step_time_s);
  EXPECT_TRUE(c.saturated & kSatStepForward);
  EXPECT_TRUE(c.saturated & kSatCollision);
  EXPECT_TRUE(c.saturated & kSatStepTime);
  EXPECT_GE(c.saturated_values, 5);
}

TEST(FootstepList, MalformedListsAreRejectedWholeWithTheIndex) {
  WalkLimits l;
  FootstepList out;
  (void)out.PushBack(Step(FootSide::kLeft, 9, 9));  // what the robot is doing now: untouched
  struct Case {
    FootstepList list;
    CommandError error;
    int index;
  };
  Case cases[5];
  (void)cases[0].list.PushBack(Step(FootSide::kLeft, 0.3, 0.1));
  (void)cases[0].list.PushBack(Step(FootSide::kLeft, 0.6, 0.1));
  cases[0].error = CommandError::kSameSideTwice;
  cases[0].index = 1;
  (void)cases[1].list.PushBack(Step(FootSide::kLeft, 0.3, kNan));
  cases[1].error = CommandError::kNonFinite;
  cases[1].index = 0;
  (void)cases[2].list.PushBack(Step(FootSide::kLeft, 0.3, 0.1));
  (void)cases[2].list.PushBack(Step(FootSide::kRight, 0.3, -0.1, 0.0, 0.0, -1.0));
  cases[2].error = CommandError::kNegativeTime;
  cases[2].index = 1;
  cases[3].error = CommandError::kEmptyList;
  cases[3].index = -1;
  (void)cases[4].list.PushBack(Step(FootSide::kLeft, 0.3, 0.1));
  (void)cases[4].list.PushBack(Step(static_cast<FootSide>(7), 0.3, 0.1));
  cases[4].error = CommandError::kBadSide;
  cases[4].index = 1;
  for (const Case& k : cases) {
    CommandCheck c;
    EXPECT_EQ(CheckFootstepList(k.list, Pose(0, 0.11), Pose(0, -0.11), l, 0.8, &out, &c), Status::kInvalidInput);
    EXPECT_EQ(c.error, k.error);
    EXPECT_EQ(c.error_index, k.index);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].pose.pos_m.x(), 9.0);
  }
}

}  // namespace
}  // namespace fw::walking
