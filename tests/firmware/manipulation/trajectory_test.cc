// trajectory_test.cc: hand trajectories (arrival, speed limits, slerp, continuity through a
// nudge) and the force servo against a spring environment.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "firmware/manipulation/force_servo.h"
#include "firmware/manipulation/hand_trajectory.h"

namespace fw::manipulation {
namespace {

Mat3 Rot(double angle, const Vec3& axis) { return Mat3(Eigen::AngleAxisd(angle, axis.normalized())); }

TEST(HandTrajectory, ArrivesAtRestWithinTheSpeedLimits) {
  HandTrajectory tr;
  tr.Hold(Vec3(0.5, -0.3, 1.0), Mat3::Identity());
  HandMotionLimits lim;
  const Vec3 goal(0.7, -0.1, 1.3);
  const Mat3 goal_rot = Rot(1.0, Vec3(0.3, 1.0, 0.2));
  ASSERT_EQ(tr.MoveTo(2.0, goal, goal_rot, 0.0, lim), Status::kOk);
  double peak = 0.0, peak_w = 0.0;
  Mat3 prev = tr.Sample(2.0).rot;
  for (double t = 2.0; t < 6.0; t += 1e-3) {
    const HandSample s = tr.Sample(t);
    peak = std::fmax(peak, s.vel_mps.norm());
    peak_w = std::fmax(peak_w, s.angvel_radps.norm());
    // Angular velocity = finite difference of the slerp (world axes).
    if (t > 2.0 + 1e-3 && t < 5.0) {
      const Eigen::AngleAxisd d(s.rot * prev.transpose());
      EXPECT_NEAR((d.angle() * d.axis() / 1e-3 - s.angvel_radps).norm(), 0.0, 2e-3);
    }
    prev = s.rot;
  }
  EXPECT_LE(peak, lim.max_speed_mps + 1e-9);
  EXPECT_LE(peak_w, lim.max_angular_speed_radps + 1e-9);
  EXPECT_GT(std::fmax(peak / lim.max_speed_mps, peak_w / lim.max_angular_speed_radps), 0.999);  // shortest duration
  const HandSample end = tr.Sample(10.0);
  EXPECT_NEAR((end.pos_m - goal).norm(), 0.0, 1e-12);
  EXPECT_NEAR((end.rot - goal_rot).norm(), 0.0, 1e-9);
  EXPECT_EQ(end.vel_mps.norm(), 0.0);
  EXPECT_TRUE(tr.Finished(10.0));
  // A given duration is kept.
  ASSERT_EQ(tr.MoveTo(10.0, goal + Vec3(0.01, 0, 0), goal_rot, 3.0, lim), Status::kOk);
  EXPECT_FALSE(tr.Finished(12.9));
  EXPECT_TRUE(tr.Finished(13.0));
  // Bad input leaves it unchanged.
  EXPECT_EQ(tr.MoveTo(11.0, Vec3(std::nan(""), 0, 0), goal_rot, 0.0, lim), Status::kInvalidInput);
  EXPECT_EQ(tr.MoveTo(11.0, goal, 2.0 * goal_rot, 0.0, lim), Status::kInvalidInput);
  EXPECT_NEAR((tr.goal_pos() - (goal + Vec3(0.01, 0, 0))).norm(), 0.0, 1e-15);
}

TEST(HandTrajectory, NudgeKeepsPositionVelocityAndAccelerationContinuous) {
  HandTrajectory tr;
  tr.Hold(Vec3::Zero(), Mat3::Identity());
  HandMotionLimits lim;
  ASSERT_EQ(tr.MoveTo(0.0, Vec3(0.3, 0.0, 0.0), Rot(0.5, Vec3::UnitZ()), 0.0, lim), Status::kOk);
  const double tn = 0.7;
  const HandSample before = tr.Sample(tn);
  ASSERT_EQ(tr.Nudge(tn, Vec3(0.0, 0.05, 0.02), Vec3(0.0, 0.0, 0.1), lim), Status::kOk);
  const HandSample after = tr.Sample(tn);
  EXPECT_NEAR((after.pos_m - before.pos_m).norm(), 0.0, 1e-12);
  EXPECT_NEAR((after.vel_mps - before.vel_mps).norm(), 0.0, 1e-12);
  EXPECT_NEAR((after.acc_mps2 - before.acc_mps2).norm(), 0.0, 1e-12);
  EXPECT_NEAR((after.rot - before.rot).norm(), 0.0, 1e-12);
  // The rotation about the same axis keeps its rate too.
  EXPECT_NEAR((after.angvel_radps - before.angvel_radps).norm(), 0.0, 1e-9);
  const HandSample end = tr.Sample(100.0);
  EXPECT_NEAR((end.pos_m - Vec3(0.3, 0.05, 0.02)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((end.rot - Rot(0.6, Vec3::UnitZ())).norm(), 0.0, 1e-9);
  EXPECT_EQ(tr.Nudge(1.0, Vec3(INFINITY, 0, 0), Vec3::Zero(), lim), Status::kInvalidInput);
}

// A wall at x = 0.5 with stiffness k behind a hand that follows its target exactly (an
// idealised position-controlled arm): the servo settles at the desired force.
TEST(ForceServo, HoldsTheDesiredForceAgainstASpring) {
  for (double k : {2000.0, 20000.0}) {
    ForceServo fs;
    ForceServoConfig cfg;
    const Vec3 normal(-1, 0, 0);  // out of the wall towards the robot
    ASSERT_EQ(fs.Start(cfg, Vec3(0.49, 0, 1), normal, 40.0), Status::kOk);
    Vec3 target(0.49, 0, 1);
    Vec3 f = Vec3::Zero();
    double peak = 0.0;
    for (int i = 0; i < 10000; ++i) {
      ASSERT_EQ(fs.Step(f, &target), Status::kOk);
      const double pen = target.x() - 0.5;
      f = Vec3(pen > 0.0 ? -k * pen : 0.0, 0, 0);  // the wall pushes back along -x
      peak = std::fmax(peak, -f.x());
    }
    EXPECT_NEAR(fs.normal_force_N(), 40.0, 0.4) << "k " << k;
    EXPECT_NEAR(-f.x(), 40.0, 0.4);
    EXPECT_LT(peak, 48.0) << "k " << k;  // overshoot below 20 % (11 % measured at 20 kN/m)
  }
  ForceServo fs;
  Vec3 target;
  EXPECT_EQ(fs.Start(ForceServoConfig{}, Vec3::Zero(), Vec3(1, 1, 0), 10.0), Status::kInvalidInput);
  EXPECT_EQ(fs.Start(ForceServoConfig{}, Vec3::Zero(), Vec3(1, 0, 0), -1.0), Status::kInvalidInput);
  ForceServoConfig bad;
  bad.gain_m_per_Ns = 0.0;
  EXPECT_EQ(fs.Start(bad, Vec3::Zero(), Vec3(1, 0, 0), 10.0), Status::kInvalidInput);
  ASSERT_EQ(fs.Start(ForceServoConfig{}, Vec3::Zero(), Vec3(1, 0, 0), 10.0), Status::kOk);
  EXPECT_EQ(fs.Step(Vec3(std::nan(""), 0, 0), &target), Status::kInvalidInput);
  // Free space: the depth stops at its cap.
  for (int i = 0; i < 20000; ++i) (void)fs.Step(Vec3::Zero(), &target);
  EXPECT_NEAR(fs.depth_m(), ForceServoConfig{}.max_depth_m, 1e-12);
}

}  // namespace
}  // namespace fw::manipulation
