// foot_placement_qp_test.cc: the Eq. 5.3 foot placement QP against an independent exact
// oracle (own Eq. 5.2 cost, minimum over all active sets of the box), its push responses and
// its failure handling.
#include "firmware/middle/foot_placement_qp.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/firmware/middle/middle_fixtures.h"
#include "tests/support/alloc_counter.h"

namespace {

using fw::Status;
using fw::Vec2;
using fw::Vec4;
using fw::middle::FootPlacementInput;
using fw::middle::FootPlacementOutput;
using fw::middle::FootPlacementQp;

// Independent evaluation of Eq. 5.3 with Eq. 5.1/5.2 written per axis.
double OracleCost(const FootPlacementInput& in, const Vec2& p) {
  const double w = in.omega_radps;
  auto step = [w](double x, double v, double c, double t, double& xo, double& vo) {
    const double ch = std::cosh(w * t), sh = std::sinh(w * t);
    xo = c + (x - c) * ch + v * sh / w;
    vo = (x - c) * w * sh + v * ch;
  };
  double cost = in.placement_weight * (p - in.planned_xy_m).squaredNorm();
  double lo[4];
  for (int ax = 0; ax < 2; ++ax) {
    double xt, vt;
    step(in.com(ax), in.com(ax + 2), in.stance_xy_m(ax), in.time_to_touchdown_s, xt, vt);
    lo[ax] = xt + vt * in.double_support_s;
    lo[ax + 2] = vt;
  }
  for (int i = 0; i < 5; ++i) {
    Vec4 x;
    for (int ax = 0; ax < 2; ++ax) {
      double xo, vo;
      step(lo[ax], lo[ax + 2], p(ax), in.samples->t_after_liftoff_s[i], xo, vo);
      x(ax) = xo;
      x(ax + 2) = vo;
    }
    const Vec4 e = x - in.samples->x_nom[i];
    cost += e.dot(in.samples->vxx[i] * e);
  }
  return cost;
}

// Exact minimiser of the quadratic OracleCost over the box in the stance frame: the quadratic is
// recovered by finite differences (exact up to rounding) and every active set is tried.
Vec2 OracleMinimiser(const FootPlacementInput& in) {
  const double c = std::cos(in.stance_yaw_rad), s = std::sin(in.stance_yaw_rad);
  fw::Mat2 rot;
  rot << c, -s, s, c;
  auto f = [&](const Vec2& q) { return OracleCost(in, in.stance_xy_m + rot * q); };
  const double h = 1e-2;
  fw::Mat2 hess;
  Vec2 grad;
  const double f0 = f(Vec2::Zero());
  for (int i = 0; i < 2; ++i) {
    Vec2 ei = Vec2::Zero();
    ei(i) = h;
    grad(i) = (f(ei) - f(-ei)) / (2 * h);
    for (int j = 0; j < 2; ++j) {
      Vec2 ej = Vec2::Zero();
      ej(j) = h;
      hess(i, j) = (f(ei + ej) - f(ei - ej) - f(-ei + ej) + f(-ei - ej)) / (4 * h * h);
    }
  }
  Vec2 lo, hi;
  fw::middle::RegionBounds(in.region, in.stance_side, lo, hi);
  double best = INFINITY;
  Vec2 best_q = Vec2::Zero();
  for (int a = 0; a < 3; ++a) {    // axis 0: free, at lo, at hi
    for (int b = 0; b < 3; ++b) {  // axis 1
      Vec2 q = Vec2::Zero();
      const int mode[2] = {a, b};
      for (int k = 0; k < 2; ++k) q(k) = mode[k] == 1 ? lo(k) : (mode[k] == 2 ? hi(k) : 0.0);
      // Minimise over the free coordinates: hess_ff q_f = -(grad_f + hess_fc q_c).
      if (a == 0 && b == 0) {
        q = hess.ldlt().solve(-grad);
      } else if (a == 0) {
        q(0) = -(grad(0) + hess(0, 1) * q(1)) / hess(0, 0);
      } else if (b == 0) {
        q(1) = -(grad(1) + hess(1, 0) * q(0)) / hess(1, 1);
      }
      if ((q.array() < lo.array() - 1e-12).any() || (q.array() > hi.array() + 1e-12).any()) continue;
      const double v = f0 + grad.dot(q) + 0.5 * q.dot(hess * q);
      if (v < best) {
        best = v;
        best_q = q;
      }
    }
  }
  return in.stance_xy_m + rot * best_q;
}

class FootPlacement : public ::testing::Test {
 protected:
  void SetUp() override {
    walk = middle_test::MakePlannedWalk();
    // Mid left stance (t = 0.25 s), the right foot swings to (0, -0.17) at t = 0.5 s.
    fw::planner::PlanSample<fw::planner::LipmModel> s;
    ASSERT_EQ(walk->plan->Sample(0.25, s), Status::kOk);
    in.com = s.x;
    in.stance_xy_m = Vec2(0.0, 0.17);
    in.stance_side = fw::planner::FootSide::kLeft;
    in.time_to_touchdown_s = 0.25;
    in.planned_xy_m = Vec2(0.0, -0.17);
    in.omega_radps = std::sqrt(9.81 / 0.88);
    in.samples = &walk->samples;
  }
  std::unique_ptr<middle_test::PlannedWalk> walk;
  FootPlacementInput in;
  FootPlacementQp qp;
  FootPlacementOutput out;
};

TEST_F(FootPlacement, OnTheNominalItStepsNearThePlannedFoothold) {
  ASSERT_EQ(qp.Solve(in, out), Status::kOk);
  // The DDP nominal (Euler, 10 ms) and Eq. 5.1 (exact) differ slightly: within 2 cm.
  EXPECT_LT((out.foot_xy_m - in.planned_xy_m).norm(), 0.02) << out.foot_xy_m.transpose();
  EXPECT_FALSE(out.on_region_boundary);
  EXPECT_LT((out.foot_xy_m - OracleMinimiser(in)).norm(), 1e-9);
  EXPECT_NEAR(out.cost, OracleCost(in, out.foot_xy_m), 1e-9 * (1.0 + out.cost));
}

TEST_F(FootPlacement, PushTowardsTheStanceSideStepsAsCloseAsAllowed) {
  in.com(3) += 0.4;  // thesis 5.2.2: +0.4 m/s to the left during left stance
  ASSERT_EQ(qp.Solve(in, out), Status::kOk);
  EXPECT_TRUE(out.on_region_boundary);
  EXPECT_NEAR(out.offset_stance_m(1), -0.17, 1e-12);  // as close to the left foot as allowed
  EXPECT_LT((out.foot_xy_m - OracleMinimiser(in)).norm(), 1e-9);
}

TEST_F(FootPlacement, PushAwayFromTheStanceSideStepsWider) {
  in.com(3) -= 0.3;
  in.com(2) += 0.6;  // and forward
  ASSERT_EQ(qp.Solve(in, out), Status::kOk);
  EXPECT_LT(out.offset_stance_m(1), -0.34 - 0.05);
  EXPECT_GT(out.offset_stance_m(0), 0.05);
  EXPECT_LT((out.foot_xy_m - OracleMinimiser(in)).norm(), 1e-9);
}

TEST_F(FootPlacement, MatchesTheOracleOverRandomStatesYawsAndDoubleSupport) {
  std::srand(7);
  auto uni = [](double a, double b) { return a + (b - a) * (std::rand() / (double)RAND_MAX); };
  for (int trial = 0; trial < 200; ++trial) {
    FootPlacementInput r = in;
    r.com += Vec4(uni(-0.1, 0.1), uni(-0.1, 0.1), uni(-1, 1), uni(-1, 1));
    r.stance_yaw_rad = uni(-0.8, 0.8);
    r.stance_side = trial % 2 ? fw::planner::FootSide::kRight : fw::planner::FootSide::kLeft;
    r.time_to_touchdown_s = uni(0.0, 0.5);
    r.double_support_s = uni(0.0, 0.1);
    r.placement_weight = uni(0.0, 50.0);
    ASSERT_EQ(qp.Solve(r, out), Status::kOk);
    const Vec2 ref = OracleMinimiser(r);
    // The oracle's finite-difference quadratic is exact to ~1e-10 relative.
    EXPECT_LT((out.foot_xy_m - ref).norm(), 1e-7) << "trial " << trial;
    Vec2 lo, hi;
    fw::middle::RegionBounds(r.region, r.stance_side, lo, hi);
    EXPECT_TRUE((out.offset_stance_m.array() >= lo.array() - 1e-12).all());
    EXPECT_TRUE((out.offset_stance_m.array() <= hi.array() + 1e-12).all());
  }
}

TEST_F(FootPlacement, InvalidInputGivesThePlannedFootholdInTheRegion) {
  in.com(0) = NAN;
  in.planned_xy_m = Vec2(0.9, 0.1);  // outside: at most 0.5 m ahead, at least 0.17 m lateral
  EXPECT_EQ(qp.Solve(in, out), Status::kInvalidInput);
  EXPECT_LT((out.foot_xy_m - Vec2(0.5, 0.0)).norm(), 1e-12);
  in.com(0) = 0.0;
  in.samples = nullptr;
  EXPECT_EQ(qp.Solve(in, out), Status::kInvalidInput);
  in.samples = &walk->samples;
  in.time_to_touchdown_s = -0.1;
  EXPECT_EQ(qp.Solve(in, out), Status::kInvalidInput);
}

TEST_F(FootPlacement, SolvesWithoutAllocating) {
  test_support::AllocationCounter counter;
  for (int i = 0; i < 1000; ++i) {
    in.com(3) = 0.001 * i;
    ASSERT_EQ(qp.Solve(in, out), Status::kOk);
  }
  EXPECT_EQ(counter.allocations(), 0);
}

}  // namespace
