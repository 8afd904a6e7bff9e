// flywheel_balance_test.cc: the two-plane LIPFM balance glue: DARE terminal value (Riccati
// residual), signs of the outputs (Eq. 5.5 / 5.9 conventions), the closed loop on the LIPFM
// plant within the angle limit and back to upright, held solves, lean rotations (finite
// differences), bad input, zero allocations.
#include "firmware/behaviour/flywheel_balance.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <memory>

#include "tests/support/alloc_counter.h"

namespace fw::behaviour {
namespace {

constexpr double kMass_kg = 174.3;
constexpr double kHeight_m = 1.15;
constexpr double kG = 9.81;

FlywheelBalanceInput AtRest() {
  FlywheelBalanceInput in;
  in.com_m = Vec3(0.0, 0.1, kHeight_m);
  in.reference_xy_m = Vec2(0.0, 0.1);
  in.support_min_xy_m = Vec2(-0.1, 0.05);  // one sole: 20 cm x 10 cm
  in.support_max_xy_m = Vec2(0.12, 0.15);
  in.com_height_m = kHeight_m;
  return in;
}

std::unique_ptr<FlywheelBalance> Configured(FlywheelBalanceConfig c = FlywheelBalanceConfig{}) {
  auto f = std::make_unique<FlywheelBalance>();
  c.enabled = true;
  c.coronal_plane = true;  // both planes (the default runs the sagittal one only)
  EXPECT_EQ(f->Configure(c, kMass_kg, kHeight_m, kG), Status::kOk);
  return f;
}

TEST(FlywheelBalance, TerminalValueSolvesTheRiccatiEquation) {
  auto f = Configured();
  const FlywheelBalanceConfig& c = f->config();
  const Mat4 q = c.q_diag.asDiagonal();
  const Mat2 r = c.r_diag.asDiagonal();
  for (int plane = 0; plane < 2; ++plane) {
    const Mat4 a = f->model(plane).A();
    const Mat<4, 2> b = f->model(plane).B();
    const Mat4& p = f->terminal_value(plane);
    const Mat2 s = r + b.transpose() * p * b;
    const Mat4 rhs = a.transpose() * p * a - a.transpose() * p * b * s.inverse() * b.transpose() * p * a + q;
    EXPECT_LT((rhs - p).norm(), 1e-8 * p.norm()) << "plane " << plane;
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat4>(p).eigenvalues().minCoeff(), 0.0);
  }
  EXPECT_DOUBLE_EQ(f->model(0).inertia_kgm2, c.inertia_sagittal_kgm2);
  EXPECT_DOUBLE_EQ(f->model(1).inertia_kgm2, c.inertia_coronal_kgm2);
}

TEST(FlywheelBalance, AtRestAsksForNothing) {
  auto f = Configured();
  FlywheelBalanceOutput out;
  ASSERT_EQ(f->Step(AtRest(), &out), Status::kOk);
  EXPECT_TRUE(out.solved);
  EXPECT_NEAR((out.cop_xy_m - Vec2(0.0, 0.1)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(out.torque_Nm.norm(), 0.0, 1e-9);
  EXPECT_NEAR(out.com_acc_xy_mps2.norm(), 0.0, 1e-9);
  EXPECT_NEAR(out.angular_momentum_rate_Nm.norm(), 0.0, 1e-9);
}

// A forward (+x) and a leftward (+y) CoM velocity: the CoP moves ahead of the CoM, the flywheel
// torques decelerate the CoM (tau_s < 0, tau_c < 0), so Ldot_y = -tau_s > 0 and Ldot_x = tau_c < 0:
// the upper body pitches forward and rolls left, into the direction of travel (the hip strategy),
// and the CoM acceleration is Eq. 5.5's.
TEST(FlywheelBalance, SignsOfAPushedState) {
  auto f = Configured();
  FlywheelBalanceInput in = AtRest();
  in.com_vel_mps = Vec3(0.6, 0.4, 0.0);
  FlywheelBalanceOutput out;
  ASSERT_EQ(f->Step(in, &out), Status::kOk);
  EXPECT_GT(out.cop_xy_m.x(), 0.0);
  EXPECT_GT(out.cop_xy_m.y(), 0.1);
  EXPECT_LT(out.torque_Nm(0), 0.0);
  EXPECT_LT(out.torque_Nm(1), 0.0);
  EXPECT_GT(out.angular_momentum_rate_Nm.y(), 0.0);
  EXPECT_LT(out.angular_momentum_rate_Nm.x(), 0.0);
  EXPECT_DOUBLE_EQ(out.angular_momentum_rate_Nm.z(), 0.0);
  // Lean accelerations (roll, pitch) = (tau_c / I_c, -tau_s / I_s).
  EXPECT_NEAR(out.lean_acc_radps2.x(), out.torque_Nm(1) / f->config().inertia_coronal_kgm2, 1e-12);
  EXPECT_NEAR(out.lean_acc_radps2.y(), -out.torque_Nm(0) / f->config().inertia_sagittal_kgm2, 1e-12);
  for (int a = 0; a < 2; ++a) {
    const double expected = kG / kHeight_m * (in.com_m(a) - out.cop_xy_m(a)) + out.torque_Nm(a) / (kMass_kg * kHeight_m);
    EXPECT_NEAR(out.com_acc_xy_mps2(a), expected, 1e-9);
    EXPECT_LE(out.cop_xy_m(a), in.support_max_xy_m(a) - f->config().cop_inset_m + 1e-9);
  }
}

// Closed loop on the continuous LIPFM plant (the model the QPs plan with): a push that the CoP
// alone cannot absorb (the sole's front edge is 12 cm ahead) is recovered with the flywheel; the
// planned lean stays within its limit and returns to upright.
TEST(FlywheelBalance, ClosedLoopRecoversWithinTheAngleLimitAndReturnsUpright) {
  auto f = Configured();
  FlywheelBalanceInput in = AtRest();
  in.com_vel_mps = Vec3(0.35, 0.0, 0.0);  // capture point 0.35 sqrt(1.15 / 9.81) = 0.120 m > 0.115 m
  FlywheelBalanceOutput out;
  double max_lean = 0.0;
  const double dt = 0.001;
  for (int k = 0; k < 6000; ++k) {
    in.dt_s = dt;
    ASSERT_EQ(f->Step(in, &out), Status::kOk) << k;
    max_lean = std::fmax(max_lean, out.lean_rad.norm());
    // Plant: xdd = g / z (x - p) + tau / (m z), per plane, with the planned flywheel torque.
    for (int a = 0; a < 2; ++a) {
      const double acc = kG / kHeight_m * (in.com_m(a) - out.cop_xy_m(a)) + out.torque_Nm(a) / (kMass_kg * kHeight_m);
      in.com_vel_mps(a) += acc * dt;
      in.com_m(a) += in.com_vel_mps(a) * dt;
    }
    ASSERT_LT(std::fabs(in.com_m.x()), 0.5) << "fell at tick " << k;
  }
  EXPECT_GT(max_lean, 0.05);  // the flywheel was used
  EXPECT_LE(max_lean, f->config().angle_max_sagittal_rad + 1e-9);
  EXPECT_LT(std::fabs(in.com_m.x()), 0.01);
  EXPECT_LT(std::fabs(in.com_vel_mps.x()), 0.01);
  EXPECT_LT(out.lean_rad.norm(), 0.02);  // back to the posture
  // The same push with the flywheel's torque bound near zero (CoP only) falls (CoP only recovers
  // 0.33 m/s, the flywheel 0.35 m/s: the lean limit and the 174 kg robot leave little to gain).
  FlywheelBalanceConfig weak;
  weak.torque_max_Nm = 1e-3;
  auto g = Configured(weak);
  in = AtRest();
  in.com_vel_mps = Vec3(0.35, 0.0, 0.0);
  bool fell = false;
  for (int k = 0; k < 6000 && !fell; ++k) {
    in.dt_s = dt;
    (void)g->Step(in, &out);
    const double acc = kG / kHeight_m * (in.com_m.x() - out.cop_xy_m.x()) + out.torque_Nm(0) / (kMass_kg * kHeight_m);
    in.com_vel_mps.x() += acc * dt;
    in.com_m.x() += in.com_vel_mps.x() * dt;
    fell = std::fabs(in.com_m.x()) > 0.5;
  }
  EXPECT_TRUE(fell);
}

TEST(FlywheelBalance, CoronalPlaneOffLeavesItAlone) {
  FlywheelBalanceConfig c;
  c.enabled = true;
  FlywheelBalance f;
  ASSERT_EQ(f.Configure(c, kMass_kg, kHeight_m, kG), Status::kOk);
  FlywheelBalanceInput in = AtRest();
  in.com_vel_mps = Vec3(0.3, 0.3, 0.0);
  FlywheelBalanceOutput out;
  ASSERT_EQ(f.Step(in, &out), Status::kOk);
  EXPECT_LT(out.torque_Nm(0), 0.0);
  EXPECT_EQ(out.torque_Nm(1), 0.0);
  EXPECT_EQ(out.cop_xy_m.y(), in.reference_xy_m.y());
  EXPECT_EQ(out.angular_momentum_rate_Nm.x(), 0.0);
  EXPECT_EQ(out.lean_rad.x(), 0.0);
}

TEST(FlywheelBalance, HeldBetweenSolves) {
  FlywheelBalanceConfig c;
  c.solve_period_ticks = 5;
  auto f = Configured(c);
  FlywheelBalanceInput in = AtRest();
  in.com_vel_mps = Vec3(0.3, 0.0, 0.0);
  FlywheelBalanceOutput out;
  ASSERT_EQ(f->Step(in, &out), Status::kOk);
  EXPECT_TRUE(out.solved);
  const Vec2 tau = out.torque_Nm;
  const Vec2 cop = out.cop_xy_m;
  for (int k = 1; k < 5; ++k) {
    in.com_vel_mps.x() += 0.05;
    ASSERT_EQ(f->Step(in, &out), Status::kOk);
    EXPECT_FALSE(out.solved) << k;
    EXPECT_EQ(out.torque_Nm, tau);
    EXPECT_EQ(out.cop_xy_m, cop);
  }
  ASSERT_EQ(f->Step(in, &out), Status::kOk);
  EXPECT_TRUE(out.solved);
  EXPECT_NE(out.torque_Nm, tau);
}

// LeanedRotation(R, lean) rotates R by lean (roll about x, pitch about y); LeanOf inverts it, and
// the lean's rate is the angular velocity: d/dt LeanedRotation(R, lean(t)) = [w]x R_leaned with
// w = (lean_rate, 0) to first order for small leans (central differences).
TEST(FlywheelBalance, LeanRotationsAgreeWithFiniteDifferences) {
  const Mat3 ref = Mat3(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  const Vec2 lean(0.12, -0.2);
  const Mat3 r = LeanedRotation(ref, lean);
  EXPECT_LT((LeanOf(r, ref) - lean).norm(), 1e-12);
  EXPECT_LT((r.transpose() * r - Mat3::Identity()).norm(), 1e-12);
  // Derivative along a lean direction at zero lean: exactly the angular velocity.
  const Vec2 rate(0.7, -0.4);
  const double h = 1e-6;
  const Mat3 rdot = (LeanedRotation(ref, h * rate) - LeanedRotation(ref, -h * rate)) / (2.0 * h);
  const Mat3 w_hat = rdot * ref.transpose();
  EXPECT_NEAR(w_hat(2, 1), rate.x(), 1e-8);
  EXPECT_NEAR(w_hat(0, 2), rate.y(), 1e-8);
  EXPECT_NEAR(w_hat(1, 0), 0.0, 1e-8);
}

TEST(FlywheelBalance, BadInputAndNotConfigured) {
  FlywheelBalance f;
  FlywheelBalanceOutput out;
  EXPECT_EQ(f.Step(AtRest(), &out), Status::kNotReady);
  EXPECT_TRUE(out.cop_xy_m.allFinite());
  FlywheelBalanceConfig c;
  c.torque_max_Nm = -1.0;
  EXPECT_EQ(f.Configure(c, kMass_kg, kHeight_m, kG), Status::kInvalidInput);
  c = FlywheelBalanceConfig{};
  c.solve_period_ticks = 0;
  EXPECT_EQ(f.Configure(c, kMass_kg, kHeight_m, kG), Status::kInvalidInput);
  auto g = Configured();
  FlywheelBalanceInput in = AtRest();
  in.com_vel_mps.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(g->Step(in, &out), Status::kInvalidInput);
  EXPECT_TRUE(out.cop_xy_m.allFinite() && out.angular_momentum_rate_Nm.allFinite() && out.com_acc_xy_mps2.allFinite());
  in = AtRest();
  in.support_min_xy_m.x() = 1.0;  // empty box
  EXPECT_EQ(g->Step(in, &out), Status::kInvalidInput);
  EXPECT_TRUE(out.cop_xy_m.allFinite());
}

TEST(FlywheelBalance, StepsWithoutAllocating) {
  auto f = Configured();
  FlywheelBalanceInput in = AtRest();
  in.com_vel_mps = Vec3(0.4, -0.3, 0.0);
  FlywheelBalanceOutput out;
  test_support::AllocationCounter counter;
  for (int k = 0; k < 20; ++k) ASSERT_EQ(f->Step(in, &out), Status::kOk);
  EXPECT_EQ(counter.allocations(), 0);
}

}  // namespace
}  // namespace fw::behaviour
