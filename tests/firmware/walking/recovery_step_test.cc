// recovery_step_test.cc: the recovery-step trigger (capture point against the support
// rectangle) and the recovery footsteps (firmware/walking/recovery_step.h).
#include "firmware/walking/recovery_step.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace fw::walking {
namespace {

// Feet 0.22 m apart, sole centres at x = 0, soles +-0.12 x +-0.057 m (the model's CoP bounds
// with a 1 cm margin, roughly), CoM 0.9 m above the soles over the centre.
RecoveryInput Standing() {
  RecoveryInput in;
  in.feet[0] = FootPose{Vec3(0.0, 0.11, 0.0), 0.0};
  in.feet[1] = FootPose{Vec3(0.0, -0.11, 0.0), 0.0};
  for (SoleRectangle& s : in.soles) s = SoleRectangle{-0.12, 0.12, -0.057, 0.057};
  in.com_m = Vec3(0.0, 0.0, 0.9);
  in.gravity_mps2 = 9.81;
  return in;
}

const double kOmega = std::sqrt(9.81 / 0.9);

TEST(RecoveryTrigger, CapturePointAgainstTheSupportRectangle) {
  RecoveryConfig c;
  RecoveryTriggerOutput out;
  RecoveryInput in = Standing();
  ASSERT_EQ(EvaluateRecoveryTrigger(c, in, &out), Status::kOk);
  EXPECT_FALSE(out.fire);
  EXPECT_NEAR(out.excursion_x_m, -0.12, 1e-12);     // the CoM over the centre: 12 cm from the toe line
  EXPECT_NEAR(out.excursion_y_m, -(0.11 + 0.057), 1e-12);
  EXPECT_NEAR(out.omega_radps, kOmega, 1e-4);
  // Forward: xi = v / omega. 0.25 m/s -> 7.6 cm (inside by 4.4 cm: no step); 0.33 m/s -> 10 cm
  // (2 cm from the toe line, inside the -3 cm region: step).
  in.com_vel_mps = Vec3(0.25, 0.0, 0.0);
  ASSERT_EQ(EvaluateRecoveryTrigger(c, in, &out), Status::kOk);
  EXPECT_NEAR(out.capture_xy_m.x(), 0.25 / kOmega, 1e-4);
  EXPECT_FALSE(out.fire);
  in.com_vel_mps = Vec3(-0.33, 0.0, 0.0);
  ASSERT_EQ(EvaluateRecoveryTrigger(c, in, &out), Status::kOk);
  EXPECT_TRUE(out.fire);
  EXPECT_NEAR(out.excursion_x_m, 0.33 / kOmega - 0.12, 1e-4);
  EXPECT_NEAR(out.direction.x(), -1.0, 1e-12);
  // Sideways the threshold is 3 cm beyond the outer sole edge (y = 0.167 m).
  in.com_vel_mps = Vec3(0.0, 0.18 * kOmega, 0.0);
  ASSERT_EQ(EvaluateRecoveryTrigger(c, in, &out), Status::kOk);
  EXPECT_FALSE(out.fire);
  in.com_vel_mps = Vec3(0.0, -0.2 * kOmega, 0.0);
  ASSERT_EQ(EvaluateRecoveryTrigger(c, in, &out), Status::kOk);
  EXPECT_TRUE(out.fire);
  EXPECT_NEAR(out.excursion_y_m, 0.2 - 0.167, 1e-9);
  // Turned feet: the rectangle turns with them (yaw 90 degrees: forward is +y).
  RecoveryInput turned = Standing();
  turned.feet[0] = FootPose{Vec3(-0.11, 0.0, 0.0), M_PI / 2};
  turned.feet[1] = FootPose{Vec3(0.11, 0.0, 0.0), M_PI / 2};
  turned.com_vel_mps = Vec3(0.0, 0.33, 0.0);
  ASSERT_EQ(EvaluateRecoveryTrigger(c, turned, &out), Status::kOk);
  EXPECT_TRUE(out.fire);
  EXPECT_NEAR(out.excursion_x_m, 0.33 / kOmega - 0.12, 1e-4);
}

TEST(RecoveryTrigger, BadInputIsRefusedAndNeverFires) {
  RecoveryConfig c;
  RecoveryTriggerOutput out;
  RecoveryInput in = Standing();
  in.com_vel_mps.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(EvaluateRecoveryTrigger(c, in, &out), Status::kInvalidInput);
  EXPECT_FALSE(out.fire);
  in = Standing();
  in.com_m.z() = 0.05;  // CoM not above the soles
  EXPECT_EQ(EvaluateRecoveryTrigger(c, in, &out), Status::kInvalidInput);
  in = Standing();
  in.soles[1].x_min_m = 0.2;  // empty rectangle
  EXPECT_EQ(EvaluateRecoveryTrigger(c, in, &out), Status::kInvalidInput);
  RecoveryConfig bad;
  bad.step_time_s = 0.3;
  EXPECT_EQ(ValidateRecoveryConfig(bad), Status::kInvalidInput);
  bad = RecoveryConfig{};
  bad.max_steps = 1;
  EXPECT_EQ(ValidateRecoveryConfig(bad), Status::kInvalidInput);
  EXPECT_EQ(ValidateRecoveryConfig(RecoveryConfig{}), Status::kOk);
  FootstepList steps;
  IgnoreStatus(steps.PushBack(FootstepTarget{}), "filled to show it is cleared");
  in = Standing();
  in.feet[0].yaw_rad = std::numeric_limits<double>::infinity();
  EXPECT_EQ(PlanRecoverySteps(RecoveryConfig{}, in, WalkLimits{}, &steps), Status::kInvalidInput);
  EXPECT_TRUE(steps.empty());
}

TEST(RecoverySteps, StepTowardsThePredictedCapturePointThenCloseTheStance) {
  RecoveryConfig c;
  const WalkLimits limits;
  FootstepList steps;
  // Backward and a little to the right: the right foot steps first, back; the left closes beside.
  RecoveryInput in = Standing();
  in.com_vel_mps = Vec3(-0.3, -0.02, 0.0);  // xi -0.29 m: within the 0.35 m backward reach
  ASSERT_EQ(PlanRecoverySteps(c, in, limits, &steps), Status::kOk);
  ASSERT_EQ(steps.size(), 2u);
  const double xi = std::exp(kOmega * c.predict_s) * (-0.3 / kOmega);  // predicted capture point x
  EXPECT_EQ(steps[0].side, FootSide::kRight);
  EXPECT_NEAR(steps[0].pose.pos_m.x(), xi, 1e-3);
  EXPECT_NEAR(steps[0].pose.pos_m.y(), std::exp(kOmega * c.predict_s) * (-0.02 / kOmega) - 0.11, 1e-3);
  EXPECT_EQ(steps[1].side, FootSide::kLeft);
  EXPECT_NEAR(steps[1].pose.pos_m.x(), xi, 1e-3);
  EXPECT_NEAR(steps[1].pose.pos_m.y() - steps[0].pose.pos_m.y(), 0.22, 1e-9);  // side by side
  for (const FootstepTarget& s : steps) EXPECT_DOUBLE_EQ(s.duration_s, c.step_time_s);
  // Far forward: each step is saturated at the reach limit from the other foot, so the chain
  // alternates until both feet are there or max_steps.
  in = Standing();
  in.com_vel_mps = Vec3(1.5, 0.0, 0.0);
  ASSERT_EQ(PlanRecoverySteps(c, in, limits, &steps), Status::kOk);
  EXPECT_EQ(steps.size(), 3u);  // left 0.85 m (limit), right to the goal (1.44 m), left beside it
  EXPECT_EQ(steps[0].side, FootSide::kLeft);  // a tie goes to the left
  double prev_x = 0.0;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    EXPECT_EQ(steps[k].side, k % 2 == 0 ? FootSide::kLeft : FootSide::kRight);
    EXPECT_LE(steps[k].pose.pos_m.x() - prev_x, limits.max_step_forward_m + 1e-9);
    EXPECT_GE(steps[k].pose.pos_m.x(), prev_x);
    prev_x = steps[k].pose.pos_m.x();
  }
  EXPECT_NEAR(steps[2].pose.pos_m.x(), steps[1].pose.pos_m.x(), 1e-9);  // the last closes beside
}

}  // namespace
}  // namespace fw::walking
