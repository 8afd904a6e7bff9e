// swing_trajectory_test.cc: the swing foot trajectory: ends, clearance, continuity, derivatives
// against finite differences, vertical landing, the heel-strike pitch.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/walking/swing_trajectory.h"

namespace fw::walking {
namespace {

struct SwingCase {
  Vec3 p0, p1;
  double yaw1, pitch1;
};

Mat3 Rz(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }
Mat3 Ry(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }

TEST(SwingTrajectory, GoesFromLiftoffToTouchdownOverTheClearance) {
  SwingShape shape;
  shape.clearance_m = 0.08;
  for (const SwingCase& k : {SwingCase{Vec3(0, 0.1, 0), Vec3(0.6, 0.12, 0), 0.3, 0.0},
                             SwingCase{Vec3(0, 0.1, 0), Vec3(0.3, 0.1, 0.15), 0.0, -0.1},   // step up, heel strike
                             SwingCase{Vec3(0, -0.1, 0.2), Vec3(0.4, -0.1, 0.0), -0.2, 0.0}}) {  // step down
    SwingTrajectory s;
    ASSERT_EQ(s.Plan(k.p0, Mat3::Identity(), k.p1, Rz(k.yaw1) * Ry(k.pitch1), 2.0, 0.6, shape), Status::kOk);
    wbc::FrameTarget a, b;
    ASSERT_EQ(s.Sample(2.0, &a), Status::kOk);
    ASSERT_EQ(s.Sample(2.6, &b), Status::kOk);
    EXPECT_TRUE(a.pos_m.isApprox(k.p0, 1e-12));
    EXPECT_TRUE(b.pos_m.isApprox(k.p1, 1e-12));
    EXPECT_TRUE(b.rot.isApprox(Rz(k.yaw1) * Ry(k.pitch1), 1e-9));
    EXPECT_NEAR(a.vel_mps.norm(), 0.0, 1e-12);
    const double apex = std::fmax(k.p0.z(), k.p1.z()) + 0.08;
    EXPECT_NEAR(s.apex_z_m(), apex, 1e-12);
    double z_max = -1e9;
    wbc::FrameTarget prev;
    (void)s.Sample(2.0, &prev);
    for (int i = 1; i <= 600; ++i) {
      const double t = 2.0 + 0.001 * i;
      wbc::FrameTarget f;
      ASSERT_EQ(s.Sample(t, &f), Status::kOk);
      z_max = std::fmax(z_max, f.pos_m.z());
      EXPECT_LE(f.pos_m.z(), apex + 1e-9);
      EXPECT_GE(f.pos_m.z(), std::fmin(k.p0.z(), k.p1.z()) - 1e-9) << "no dip below the lower sole";
      EXPECT_LT((f.pos_m - prev.pos_m).norm(), 0.01) << "continuous";
      // Derivatives against finite differences (position and orientation).
      if (i > 1 && i < 599) {
        const double d = 1e-6;
        wbc::FrameTarget lo, hi;
        (void)s.Sample(t - d, &lo);
        (void)s.Sample(t + d, &hi);
        EXPECT_TRUE(f.vel_mps.isApprox((hi.pos_m - lo.pos_m) / (2 * d), 1e-4) || f.vel_mps.norm() < 1e-6);
        EXPECT_LT((f.acc_mps2 - (hi.vel_mps - lo.vel_mps) / (2 * d)).norm(), 1e-3);
        const Eigen::AngleAxisd dr(Mat3(hi.rot * lo.rot.transpose()));
        EXPECT_LT((f.angvel_radps - dr.angle() * dr.axis() / (2 * d)).norm(), 1e-5);
        EXPECT_LT((f.angacc_radps2 - (hi.angvel_radps - lo.angvel_radps) / (2 * d)).norm(), 1e-3);
      }
      prev = f;
    }
    EXPECT_NEAR(z_max, apex, 1e-4);
    // The last 10 % of the swing is vertical: the foot is over its touchdown point.
    wbc::FrameTarget late;
    (void)s.Sample(2.0 + 0.95 * 0.6, &late);
    EXPECT_NEAR((late.pos_m.head<2>() - k.p1.head<2>()).norm(), 0.0, 1e-12);
  }
}

TEST(SwingTrajectory, TouchdownVelocityAndBadInput) {
  SwingShape shape;
  shape.touchdown_velocity_mps = -0.2;
  SwingTrajectory s;
  ASSERT_EQ(s.Plan(Vec3::Zero(), Mat3::Identity(), Vec3(0.3, 0, 0), Mat3::Identity(), 0.0, 0.5, shape), Status::kOk);
  wbc::FrameTarget f;
  (void)s.Sample(0.5 - 1e-6, &f);
  EXPECT_NEAR(f.vel_mps.z(), -0.2, 1e-4);
  SwingTrajectory t;
  wbc::FrameTarget g;
  EXPECT_EQ(t.Sample(0.0, &g), Status::kNotReady);
  EXPECT_EQ(t.Plan(Vec3(NAN, 0, 0), Mat3::Identity(), Vec3::Zero(), Mat3::Identity(), 0.0, 0.5, SwingShape{}),
            Status::kInvalidInput);
  EXPECT_EQ(t.Plan(Vec3::Zero(), Mat3::Identity(), Vec3::Zero(), Mat3::Identity(), 0.0, 0.0, SwingShape{}),
            Status::kInvalidInput);
  SwingShape bad;
  bad.xy_end_fraction = 0.0;
  EXPECT_EQ(ValidateSwingShape(bad), Status::kInvalidInput);
  bad = SwingShape{};
  bad.touchdown_velocity_mps = 0.1;
  EXPECT_EQ(ValidateSwingShape(bad), Status::kInvalidInput);
  EXPECT_FALSE(t.planned());
}

// Step timing (6.1.1): a swing re-planned mid-air to a moved touchdown and foothold continues
// from the state it was commanded at (position, velocity and acceleration at the re-plan
// instant), lands on the new foothold at the new time at rest in xy, and its samples are the
// derivatives of each other (finite differences). Shortened before and after the apex, lengthened.
TEST(SwingTrajectory, ReplanContinuesFromTheCommandedStateAndLandsAtTheNewTime) {
  SwingShape shape;
  shape.touchdown_velocity_mps = -0.1;
  struct Case {
    double t_replan, end;
  };
  for (const Case k : {Case{2.15, 2.45}, Case{2.4, 2.55}, Case{2.2, 2.9}}) {
    SwingTrajectory s;
    ASSERT_EQ(s.Plan(Vec3(0, 0.1, 0), Mat3::Identity(), Vec3(0.5, 0.12, 0), Rz(0.2), 2.0, 0.7, shape), Status::kOk);
    wbc::FrameTarget from;
    ASSERT_EQ(s.Sample(k.t_replan, &from), Status::kOk);
    from.vel_mps.x() += 0.05;  // the commanded state includes the Eq. 5.4 blend's rate
    from.pos_m.y() += 0.01;
    const Vec3 p1(0.6, 0.05, 0.0);
    EXPECT_EQ(s.Replan(k.t_replan, from, p1, k.t_replan, shape), Status::kInvalidInput) << "ends now";
    ASSERT_EQ(s.Replan(k.t_replan, from, p1, k.end, shape), Status::kOk);
    EXPECT_TRUE(s.replanned());
    EXPECT_NEAR(s.end_s(), k.end, 1e-12);
    wbc::FrameTarget a;
    ASSERT_EQ(s.Sample(k.t_replan, &a), Status::kOk);
    EXPECT_TRUE(a.pos_m.isApprox(from.pos_m, 1e-12)) << a.pos_m.transpose() << " vs " << from.pos_m.transpose();
    EXPECT_LT((a.vel_mps - from.vel_mps).norm(), 1e-12);
    EXPECT_LT((a.acc_mps2 - from.acc_mps2).norm(), 1e-9);
    EXPECT_TRUE(a.rot.isApprox(from.rot, 1e-12));
    EXPECT_LT((a.angvel_radps - from.angvel_radps).norm(), 1e-12);
    wbc::FrameTarget e;
    ASSERT_EQ(s.Sample(k.end, &e), Status::kOk);
    EXPECT_LT((e.pos_m - p1).norm(), 1e-12) << "on the new foothold at the new time";
    EXPECT_LT(e.vel_mps.head<2>().norm(), 1e-12);
    ASSERT_EQ(s.Sample(k.end - 1e-7, &e), Status::kOk);
    EXPECT_NEAR(e.vel_mps.z(), -0.1, 1e-4) << "comes down with the shape's touchdown velocity";
    EXPECT_TRUE(e.rot.isApprox(Rz(0.2), 1e-9));
    // Finite differences of position and velocity along the rest of the swing.
    constexpr double h = 1e-6;
    for (double t = k.t_replan + 0.0037; t < k.end - 0.005; t += 0.01) {  // off the segment ends (jerk steps there)
      wbc::FrameTarget m, p;
      (void)s.Sample(t - h, &m);
      (void)s.Sample(t + h, &p);
      wbc::FrameTarget c;
      (void)s.Sample(t, &c);
      EXPECT_LT(((p.pos_m - m.pos_m) / (2 * h) - c.vel_mps).norm(), 1e-5) << "t " << t;
      EXPECT_LT(((p.vel_mps - m.vel_mps) / (2 * h) - c.acc_mps2).norm(), 1e-4 * (1.0 + c.acc_mps2.norm())) << "t " << t;
      EXPECT_GE(c.pos_m.z(), -1e-9) << "stays above the ground";
    }
  }
  SwingTrajectory unplanned;
  EXPECT_EQ(unplanned.Replan(0.0, wbc::FrameTarget{}, Vec3::Zero(), 1.0, shape), Status::kNotReady);
}

}  // namespace
}  // namespace fw::walking
