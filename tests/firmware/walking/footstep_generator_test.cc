// footstep_generator_test.cc: footsteps from velocity commands: straight walking at the commanded
// speed, turning in place, arcs, sidestepping, distance limits with a closing step, and the
// feet never crossing whatever the command.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/walking/footstep_generator.h"

namespace fw::walking {
namespace {

FootPose Pose(double x, double y, double yaw = 0.0) { return FootPose{Vec3(x, y, 0.0), yaw}; }

GeneratorInput Input(double vx, double vy, double wz, int count, double step_s = 0.8) {
  GeneratorInput in;
  in.velocity = VelocityCommand{vx, vy, wz, step_s};
  in.left = Pose(0.0, 0.11);
  in.right = Pose(0.0, -0.11);
  in.first_swing = FootSide::kLeft;
  in.width_m = 0.22;
  in.count = count;
  return in;
}

// Every step clears the foot it is taken from (corners beyond the stance sole's edge).
void ExpectNoCrossing(const GeneratorInput& in, const GeneratorOutput& out, const WalkLimits& l) {
  FootPose feet[2] = {in.left, in.right};
  for (const FootstepTarget& s : out.steps) {
    const FootPose& stance = feet[SideIndex(OtherSide(s.side))];
    const FootPose rel = Relative(stance, s.pose);
    for (double sx : {-1.0, 1.0}) {
      for (double sy : {-1.0, 1.0}) {
        const Vec2 c = rel.pos_m.head<2>() + Rot2(rel.yaw_rad) * Vec2(sx * l.sole_half_length_m, sy * l.sole_half_width_m);
        EXPECT_GE(LateralSign(s.side) * c.y(), l.sole_half_width_m + l.collision_margin_m - 1e-9);
      }
    }
    feet[SideIndex(s.side)] = s.pose;
  }
}

TEST(FootstepGenerator, StraightWalkAdvancesOneStepLengthPerStepAlternating) {
  WalkLimits l;
  GeneratorOutput out;
  CommandCheck c;
  const GeneratorInput in = Input(0.4, 0.0, 0.0, 6);
  ASSERT_EQ(GenerateFootsteps(in, l, &out, &c), Status::kOk);
  ASSERT_EQ(out.steps.size(), 6u);
  EXPECT_FALSE(out.closes);
  EXPECT_EQ(c.saturated, 0u);
  for (std::size_t k = 0; k < 6; ++k) {
    const FootstepTarget& s = out.steps[k];
    EXPECT_EQ(s.side, k % 2 == 0 ? FootSide::kLeft : FootSide::kRight);
    EXPECT_NEAR(s.pose.pos_m.x(), 0.32 * static_cast<double>(k + 1), 1e-12);  // 0.4 m/s x 0.8 s
    EXPECT_NEAR(s.pose.pos_m.y(), k % 2 == 0 ? 0.11 : -0.11, 1e-12);
    EXPECT_NEAR(s.pose.yaw_rad, 0.0, 1e-12);
    EXPECT_EQ(s.duration_s, 0.8);
  }
  EXPECT_NEAR(out.distance_m, 6 * 0.32, 1e-12);
}

TEST(FootstepGenerator, TurningInPlaceRotatesTheFeetAboutTheirCentre) {
  WalkLimits l;
  GeneratorOutput out;
  CommandCheck c;
  const GeneratorInput in = Input(0.0, 0.0, 0.25, 8);  // 0.2 rad per step
  ASSERT_EQ(PreferredFirstSwing(in.velocity), FootSide::kLeft);
  ASSERT_EQ(GenerateFootsteps(in, l, &out, &c), Status::kOk);
  for (std::size_t k = 0; k < out.steps.size(); ++k) {
    const FootstepTarget& s = out.steps[k];
    EXPECT_NEAR(s.pose.pos_m.head<2>().norm(), 0.11, 1e-9) << "feet stay on the circle around the centre";
    // The left foot leads the turn by half a step (opens 0.4 rad), the right trails (parallel).
    const double lead = s.side == FootSide::kLeft ? 0.1 : -0.1;
    EXPECT_NEAR(s.pose.yaw_rad, WrapAngle(0.2 * static_cast<double>(k + 1) + lead), 1e-9);
    if (k > 0 && s.side == FootSide::kRight) {
      EXPECT_NEAR(s.pose.yaw_rad, out.steps[k - 1].pose.yaw_rad, 1e-9);
    }
  }
  EXPECT_EQ(c.saturated, 0u);
  ExpectNoCrossing(in, out, l);
}

TEST(FootstepGenerator, AnArcOfTwoMetresRadiusKeepsTheCentreOnTheCircle) {
  WalkLimits l;
  GeneratorOutput out;
  CommandCheck c;
  const double radius = 2.0, v = 0.3;
  GeneratorInput in = Input(v, 0.0, v / radius, 40);
  ASSERT_EQ(GenerateFootsteps(in, l, &out, &c), Status::kOk);
  // The centre of the circle is at (0, R) from the starting centre (0, 0).
  for (std::size_t k = 1; k < out.steps.size(); ++k) {
    const Vec2 mid = 0.5 * (out.steps[k].pose.pos_m.head<2>() + out.steps[k - 1].pose.pos_m.head<2>());
    // The midpoint of consecutive feet lies between two frames on the arc: within 1 cm of R.
    EXPECT_NEAR((mid - Vec2(0.0, radius)).norm(), radius, 0.01) << k;
  }
  EXPECT_EQ(c.saturated, 0u);
  ExpectNoCrossing(in, out, l);
}

TEST(FootstepGenerator, SidesteppingMovesLaterallyWithoutCrossing) {
  WalkLimits l;
  for (double vy : {0.2, -0.2}) {
    GeneratorOutput out;
    CommandCheck c;
    GeneratorInput in = Input(0.0, vy, 0.0, 10);
    in.first_swing = PreferredFirstSwing(in.velocity);
    EXPECT_EQ(in.first_swing, vy > 0 ? FootSide::kLeft : FootSide::kRight);
    ASSERT_EQ(GenerateFootsteps(in, l, &out, &c), Status::kOk);
    EXPECT_EQ(c.saturated, 0u) << "0.54 m wide at most";
    ExpectNoCrossing(in, out, l);
    const FootstepTarget& last = out.steps[out.steps.size() - 1];
    const FootstepTarget& prev = out.steps[out.steps.size() - 2];
    const double centre_y = 0.5 * (last.pose.pos_m.y() + prev.pose.pos_m.y());
    // 10 steps of 0.16 m of the frame; the mean of the last two feet trails it by half a step.
    EXPECT_NEAR(centre_y, vy * 0.8 * 9.5, 0.05) << vy;
    for (const FootstepTarget& s : out.steps) EXPECT_NEAR(s.pose.pos_m.x(), 0.0, 1e-12);
  }
}

TEST(FootstepGenerator, DistanceLimitShortensTheLastStepAndCloses) {
  WalkLimits l;
  GeneratorOutput out;
  CommandCheck c;
  GeneratorInput in = Input(0.4, 0.0, 0.0, 10);
  in.remaining_distance_m = 1.0;  // 3 full steps of 0.32 m and one of 0.04 m
  ASSERT_EQ(GenerateFootsteps(in, l, &out, &c), Status::kOk);
  EXPECT_TRUE(out.closes);
  ASSERT_EQ(out.steps.size(), 5u);
  EXPECT_NEAR(out.distance_m, 1.0, 1e-12);
  EXPECT_NEAR(out.steps[3].pose.pos_m.x(), 1.0, 1e-12);
  EXPECT_NEAR(out.steps[4].pose.pos_m.x(), 1.0, 1e-12);  // the closing step beside it
  EXPECT_NEAR(std::fabs(out.steps[4].pose.pos_m.y() - out.steps[3].pose.pos_m.y()), 0.22, 1e-12);
  // A limit already reached: one closing step, no advance.
  in.remaining_distance_m = 0.0;
  ASSERT_EQ(GenerateFootsteps(in, l, &out, &c), Status::kOk);
  ASSERT_EQ(out.steps.size(), 1u);
  EXPECT_TRUE(out.closes);
  EXPECT_NEAR(out.steps[0].pose.pos_m.x(), 0.0, 1e-12);
  EXPECT_NEAR(out.steps[0].pose.pos_m.y(), 0.11, 1e-12);
}

TEST(FootstepGenerator, CloseAfterEndsWithTheFeetTogether) {
  WalkLimits l;
  GeneratorOutput out;
  CommandCheck c;
  GeneratorInput in = Input(0.4, 0.0, 0.0, 3);
  in.close_after = true;
  ASSERT_EQ(GenerateFootsteps(in, l, &out, &c), Status::kOk);
  ASSERT_EQ(out.steps.size(), 3u);
  EXPECT_TRUE(out.closes);
  EXPECT_NEAR(out.steps[2].pose.pos_m.x(), out.steps[1].pose.pos_m.x(), 1e-12);
}

TEST(FootstepGenerator, ExtremeCommandsAreSaturatedPerStepAndNeverCross) {
  WalkLimits l;
  for (double wz : {-3.0, 3.0}) {
    for (double vy : {-2.0, 2.0}) {
      GeneratorOutput out;
      CommandCheck c;
      // Unchecked extreme command (as if a caller skipped CheckVelocityCommand).
      GeneratorInput in = Input(3.0, vy, wz, 12, 0.5);
      ASSERT_EQ(GenerateFootsteps(in, l, &out, &c), Status::kOk);
      EXPECT_GT(c.saturated_values, 0);
      ExpectNoCrossing(in, out, l);
      FootPose feet[2] = {in.left, in.right};
      for (const FootstepTarget& s : out.steps) {
        const FootPose rel = Relative(feet[SideIndex(OtherSide(s.side))], s.pose);
        EXPECT_LE(rel.pos_m.x(), l.max_step_forward_m + 1e-12);
        EXPECT_LE(std::fabs(rel.pos_m.y()), l.max_step_width_m + 1e-12);
        EXPECT_LE(LateralSign(s.side) * rel.yaw_rad, l.max_yaw_outward_rad + 1e-12);
        EXPECT_GE(LateralSign(s.side) * rel.yaw_rad, -l.max_yaw_inward_rad - 1e-12);
        feet[SideIndex(s.side)] = s.pose;
      }
    }
  }
}

TEST(FootstepGenerator, BadInputIsRejected) {
  WalkLimits l;
  GeneratorOutput out;
  CommandCheck c;
  GeneratorInput in = Input(0.4, 0.0, 0.0, 3);
  in.velocity.vx_mps = std::nan("");
  EXPECT_EQ(GenerateFootsteps(in, l, &out, &c), Status::kInvalidInput);
  EXPECT_TRUE(out.steps.empty());
  in = Input(0.4, 0.0, 0.0, 0);
  EXPECT_EQ(GenerateFootsteps(in, l, &out, &c), Status::kInvalidInput);
  in = Input(0.4, 0.0, 0.0, 3, 0.0);
  EXPECT_EQ(GenerateFootsteps(in, l, &out, &c), Status::kInvalidInput);
}

}  // namespace
}  // namespace fw::walking
