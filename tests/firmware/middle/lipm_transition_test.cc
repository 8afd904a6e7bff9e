// lipm_transition_test.cc: Eq. 5.1 against RK4 integration of the LIPM ODE, and its semigroup
// property; the Eq. 5.4 swing blend.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/middle/lipm_transition.h"
#include "firmware/middle/swing_blend.h"

namespace {

using fw::Vec2;
using fw::Vec3;
using fw::Vec4;

// RK4 of xdd = w^2 (x - p) per axis, 1e-4 s steps.
Vec4 Rk4(double w, Vec4 x, const Vec2& p, double t) {
  const int n = static_cast<int>(std::round(t / 1e-4));
  const double h = t / n;
  auto f = [&](const Vec4& s) {
    Vec4 d;
    d << s(2), s(3), w * w * (s(0) - p(0)), w * w * (s(1) - p(1));
    return d;
  };
  for (int i = 0; i < n; ++i) {
    const Vec4 k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

TEST(LipmTransition, MatchesNumericalIntegration) {
  const double w = std::sqrt(9.81 / 0.88);
  const Vec4 x0(0.05, -0.12, 0.3, -0.4);
  const Vec2 p(0.1, -0.17);
  for (double t : {0.0, 0.01, 0.25, 0.5, 1.3}) {
    const Vec4 closed = fw::middle::LipmPropagate(w, x0, p, t);
    const Vec4 ref = t == 0.0 ? x0 : Rk4(w, x0, p, t);
    EXPECT_LT((closed - ref).cwiseAbs().maxCoeff(), 1e-10 * (1.0 + ref.norm())) << "t " << t;
  }
}

TEST(LipmTransition, ComposesOverTime) {
  const double w = 3.3;
  const auto a1 = fw::middle::LipmAxisTransition(w, 0.2);
  const auto a2 = fw::middle::LipmAxisTransition(w, 0.35);
  const auto a12 = fw::middle::LipmAxisTransition(w, 0.55);
  EXPECT_LT((a2.a * a1.a - a12.a).norm(), 1e-12);
  // Same CoP over both intervals: B(t1 + t2) = A(t2) B(t1) + B(t2).
  EXPECT_LT((a2.a * a1.b + a2.b - a12.b).norm(), 1e-12);
  // At the CoP with zero velocity the state is an equilibrium: A [p; 0] + B p = [p; 0].
  const fw::Vec2 eq(0.3, 0.0);
  EXPECT_LT((a12.a * eq + a12.b * 0.3 - eq).norm(), 1e-12);
}

TEST(SwingBlend, AlphaRampsOverTheSwingThenHolds) {
  using fw::middle::SwingBlendAlpha;
  EXPECT_DOUBLE_EQ(SwingBlendAlpha(1.0, 1.0, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(SwingBlendAlpha(1.2, 1.0, 0.5), 0.4);
  EXPECT_DOUBLE_EQ(SwingBlendAlpha(1.5, 1.0, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(SwingBlendAlpha(3.0, 1.0, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(SwingBlendAlpha(0.9, 1.0, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(SwingBlendAlpha(NAN, 1.0, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(SwingBlendAlpha(1.2, 1.0, 0.0), 1.0);
}

TEST(SwingBlend, TargetAccelerationIsEquation54) {
  fw::middle::SwingBlendInput in;
  in.x_des_m = Vec3(0.2, -0.1, 0.08);
  in.xd_des_mps = Vec3(1.0, 0.0, 0.2);
  in.xdd_des_mps2 = Vec3(0.5, 0.1, -3.0);
  in.planned_m = Vec3(0.3, -0.17, 0.0);
  in.optimised_m = Vec3(0.4, -0.25, 0.0);
  in.x_m = Vec3(0.19, -0.11, 0.07);
  in.xd_mps = Vec3(0.9, 0.05, 0.25);
  in.kp_per_s2 = 400.0;
  in.kd_per_s = 40.0;
  in.liftoff_s = 2.0;
  in.swing_duration_s = 0.5;
  in.t_s = 2.125;  // alpha = 0.25
  const Vec3 a = fw::middle::SwingTargetAcceleration(in);
  const Vec3 expect = 400.0 * (in.x_des_m + 0.25 * (in.optimised_m - in.planned_m) - in.x_m) +
                      40.0 * (in.xd_des_mps - in.xd_mps) + in.xdd_des_mps2;
  EXPECT_LT((a - expect).norm(), 1e-12);
  // At liftoff the correction is absent; at the end it is complete.
  in.t_s = 2.0;
  EXPECT_LT((fw::middle::SwingTargetAcceleration(in) -
             (400.0 * (in.x_des_m - in.x_m) + 40.0 * (in.xd_des_mps - in.xd_mps) +
              in.xdd_des_mps2)).norm(), 1e-12);
  in.t_s = 2.6;
  EXPECT_NEAR(fw::middle::SwingTargetAcceleration(in)(0),
              400.0 * (0.2 + 0.1 - 0.19) + 40.0 * 0.1 + 0.5, 1e-12);
}

}  // namespace
