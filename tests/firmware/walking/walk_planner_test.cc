// walk_planner_test.cc: the walking planner face: plans in the stance-ground frame come back in
// world heights, the sampled acceleration is the model's, the policy gives the model's
// acceleration at the nominal, and the value-function term (Eq. 3.22) reproduces V_xx and sits
// at the minimum of the local model of Eq. 2.2 (checked against the quadratic itself).
#include <gtest/gtest.h>

#include <memory>

#include "firmware/walking/walk_planner.h"

namespace fw::walking {
namespace {

planner::PlanRequest Walk(double t0, double ground_z) {
  planner::PlanRequest r;
  r.t0_s = t0;
  r.horizon_s = 2.4;
  r.double_support_s = 0.1;
  r.com_height_m = 1.1;
  for (int i = 0; i < 4; ++i) {
    planner::Footstep f;
    f.side = i % 2 == 0 ? planner::FootSide::kLeft : planner::FootSide::kRight;
    f.pos_m = Vec3(0.3 * i, i % 2 == 0 ? 0.11 : -0.11, ground_z);
    f.touchdown_s = t0 + 0.8 * i;
    (void)r.footsteps.PushBack(f);
  }
  return r;
}

class WalkPlannerTest : public ::testing::TestWithParam<PlannerModel> {};

TEST_P(WalkPlannerTest, PlansComeBackInWorldHeightsWithTheModelsAcceleration) {
  for (double ground : {0.0, 0.37}) {
    auto p = std::make_unique<WalkPlanner>();
    ASSERT_EQ(p->Configure(GetParam(), HandoffConfig{1, true}, planner::DdpConfig{}, 174.3, 9.81, 1.1), Status::kOk);
    Vec6 x0;
    x0 << 0.0, 0.11, ground + 1.1, 0.0, 0.0, 0.0;
    ASSERT_EQ(p->Request(fw::probe::Probe{}, 1, Walk(1.0, ground), x0, ground), Status::kOk);
    EXPECT_FALSE(p->Update(1));
    ASSERT_TRUE(p->Update(2));
    EXPECT_EQ(p->ground_z(), ground);
    ComPlanPoint a;
    ASSERT_EQ(p->Sample(1.0, &a), Status::kOk);
    EXPECT_NEAR(a.com_m.z(), ground + 1.1, 1e-9);
    EXPECT_NEAR(a.com_m.y(), 0.11, 1e-9);
    ComPlanPoint b;
    ASSERT_EQ(p->Sample(2.0, &b), Status::kOk);
    EXPECT_NEAR(b.com_m.z(), ground + 1.1, 0.02) << "held near the desired height above the ground";
    // The policy at the nominal state gives the nominal's acceleration.
    Vec6 xn;
    xn << b.com_m, b.com_vel_mps;
    Vec3 acc;
    Vec2 cop;
    ASSERT_EQ(p->Policy(2.0, xn, &acc, &cop), Status::kOk);
    EXPECT_LT((acc - b.com_acc_mps2).norm(), 0.02);
    EXPECT_LT((cop - b.cop_m).norm(), 1e-6);
  }
}

TEST_P(WalkPlannerTest, ValueFunctionTermIsTheLocalModelsMinimum) {
  auto p = std::make_unique<WalkPlanner>();
  ASSERT_EQ(p->Configure(GetParam(), HandoffConfig{1, true}, planner::DdpConfig{}, 174.3, 9.81, 1.1), Status::kOk);
  Vec6 x0;
  x0 << 0.0, 0.11, 1.1, 0.0, 0.0, 0.0;
  ASSERT_EQ(p->Request(fw::probe::Probe{}, 0, Walk(0.0, 0.0), x0, 0.0), Status::kOk);
  (void)p->Update(1);
  const bool planar = GetParam() == PlannerModel::kLipm;
  for (double t : {0.3, 1.0, 1.7}) {
    ComPlanPoint s;
    ASSERT_EQ(p->Sample(t, &s), Status::kOk);
    Mat6 v;
    Vec6 xs;
    ASSERT_TRUE(ValueFunctionTerm(s, planar, &v, &xs));
    EXPECT_LT((v.transpose() * v - s.vxx).norm(), 1e-9 * (1.0 + s.vxx.norm()));
    // Eq. 2.2 around the nominal: its gradient vanishes at X*.
    const Vec6 grad = s.vx + s.vxx * (xs - s.x_nom);
    EXPECT_LT(grad.norm(), 1e-9 * (1.0 + s.vx.norm()));
    if (planar) {
      EXPECT_EQ(xs(2), s.x_nom(2));
      EXPECT_EQ(v.row(2).norm() + v.row(5).norm(), 0.0);
    }
  }
  ComPlanPoint bad;
  bad.vxx = -Mat6::Identity();
  Mat6 v = Mat6::Constant(7.0);
  Vec6 xs = Vec6::Constant(7.0);
  EXPECT_FALSE(ValueFunctionTerm(bad, false, &v, &xs));
  EXPECT_EQ(v(0, 0), 7.0) << "untouched";
}

INSTANTIATE_TEST_SUITE_P(Models, WalkPlannerTest, ::testing::Values(PlannerModel::kPointMass, PlannerModel::kLipm));

}  // namespace
}  // namespace fw::walking
