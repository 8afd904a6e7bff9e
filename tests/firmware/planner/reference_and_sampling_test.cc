// reference_and_sampling_test.cc: the square-wave / double-support reference from footsteps, and
// sampling the plan buffer (interpolation, hold, clamping, policy and value queries).
#include <gtest/gtest.h>

#include <memory>

#include "firmware/planner/com_planner.h"
#include "tests/firmware/planner/plan_fixtures.h"
#include "tests/support/alloc_counter.h"

namespace {

using fw::Status;
using fw::planner::LipmModel;
using fw::planner::LipmPlanner;
using fw::planner::ReferenceAt;

TEST(Reference, SquareWaveCopAtTheStanceFoot) {
  const double heights[4] = {0.0, 0.1, 0.2, 0.3};
  const auto r = planner_test::ThreeStepWalk(0.6, 3.0, heights);
  auto p = ReferenceAt(r, 0.3);
  EXPECT_EQ(p.stance_index, 0);
  EXPECT_EQ(p.cop_xy_m, fw::Vec2(0.0, 0.1));
  EXPECT_DOUBLE_EQ(p.com_z_m, 0.88);
  p = ReferenceAt(r, 0.6);  // touchdown instant: the new foot
  EXPECT_EQ(p.stance_index, 1);
  EXPECT_EQ(p.cop_xy_m, fw::Vec2(0.3, -0.1));
  EXPECT_DOUBLE_EQ(p.com_z_m, 0.98);
  p = ReferenceAt(r, 0.6 - 1e-6);
  EXPECT_EQ(p.stance_index, 0);
  p = ReferenceAt(r, 10.0);  // after the last touchdown: the last foot forever
  EXPECT_EQ(p.stance_index, 3);
  EXPECT_DOUBLE_EQ(p.com_z_m, 1.18);
  p = ReferenceAt(r, -1.0);
  EXPECT_EQ(p.stance_index, 0);
}

TEST(Reference, DoubleSupportBlendsSmoothly) {
  auto r = planner_test::ThreeStepWalk(0.6, 3.0, nullptr, 0.1);
  const auto mid = ReferenceAt(r, 0.65);  // s = 0.5: smoothstep 0.5
  EXPECT_NEAR(mid.cop_xy_m(0), 0.15, 1e-12);
  EXPECT_NEAR(mid.cop_xy_m(1), 0.0, 1e-12);
  const auto q = ReferenceAt(r, 0.625);  // s = 0.25: 3/16 - 2/64 = 0.15625
  EXPECT_NEAR(q.cop_xy_m(0), 0.3 * 0.15625, 1e-12);
  EXPECT_NEAR(ReferenceAt(r, 0.7 + 1e-9).cop_xy_m(0), 0.3, 1e-12);
  // Continuous through the touchdown.
  EXPECT_NEAR(ReferenceAt(r, 0.6 + 1e-7).cop_xy_m(0), ReferenceAt(r, 0.6 - 1e-7).cop_xy_m(0),
              1e-9);
  // A double support longer than a stance is rejected.
  r.double_support_s = 0.7;
  EXPECT_EQ(fw::planner::ValidatePlanRequest(r), Status::kInvalidInput);
  r.double_support_s = 0.1;
  r.footsteps.Clear();
  EXPECT_EQ(fw::planner::ValidatePlanRequest(r), Status::kInvalidInput);
}

class PlanSampling : public ::testing::Test {
 protected:
  void SetUp() override {
    planner = std::make_unique<LipmPlanner>();
    plan = std::make_unique<LipmPlanner::Plan>();
    auto r = planner_test::ThreeStepWalk();
    r.t0_s = 2.0;  // plans start at an arbitrary time
    for (auto& f : r.footsteps) f.touchdown_s += 2.0;
    LipmModel::State x0;
    x0 << 0.0, 0.0, 0.1, 0.2;
    ASSERT_EQ(planner->MakePlan(r, x0, *plan), Status::kOk);
  }
  std::unique_ptr<LipmPlanner> planner;
  std::unique_ptr<LipmPlanner::Plan> plan;
};

TEST_F(PlanSampling, KnotsAreExactAndBetweenKnotsStatesInterpolateControlsHold) {
  fw::planner::PlanSample<LipmModel> s;
  ASSERT_EQ(plan->Sample(2.0 + 0.37, s), Status::kOk);
  EXPECT_FALSE(s.clamped);
  EXPECT_LT((s.x - plan->x[37]).norm(), 1e-12);
  EXPECT_LT((s.vxx - plan->vxx[37]).norm(), 1e-12);
  ASSERT_EQ(plan->Sample(2.0 + 0.3725, s), Status::kOk);
  const LipmModel::State expect_x = 0.75 * plan->x[37] + 0.25 * plan->x[38];
  EXPECT_LT((s.x - expect_x).norm(), 1e-12);
  EXPECT_LT((s.vx - (0.75 * plan->vx[37] + 0.25 * plan->vx[38])).norm(), 1e-12);
  EXPECT_NEAR(s.v0, 0.75 * plan->v0[37] + 0.25 * plan->v0[38], 1e-12);
  EXPECT_EQ(s.u, plan->u[37]);
  EXPECT_EQ(s.k, plan->k[37]);
}

TEST_F(PlanSampling, OutsideTheHorizonClampsToTheEndsAndTheTerminalLqr) {
  fw::planner::PlanSample<LipmModel> s;
  ASSERT_EQ(plan->Sample(1.0, s), Status::kOk);
  EXPECT_TRUE(s.clamped);
  EXPECT_EQ(s.x, plan->x[0]);
  ASSERT_EQ(plan->Sample(100.0, s), Status::kOk);
  EXPECT_TRUE(s.clamped);
  EXPECT_EQ(s.x, plan->x[300]);
  EXPECT_EQ(s.vxx, planner->ddp().terminal_p());
  EXPECT_EQ(s.k, planner->ddp().terminal_k());
  EXPECT_EQ(plan->Sample(NAN, s), Status::kInvalidInput);
  EXPECT_DOUBLE_EQ(plan->EndTime(), 5.0);
}

TEST_F(PlanSampling, PolicyAndValueFollowEquations22And23) {
  LipmModel::State q = plan->x[120];
  q(2) += 0.05;
  LipmModel::Control u;
  ASSERT_EQ(plan->Policy(2.0 + 1.2, q, u), Status::kOk);
  EXPECT_LT((u - (plan->u[120] - plan->k[120] * (q - plan->x[120]))).norm(), 1e-14);
  double v = 0.0;
  ASSERT_EQ(plan->Value(2.0 + 1.2, q, v), Status::kOk);
  const LipmModel::State d = q - plan->x[120];
  EXPECT_NEAR(v, plan->v0[120] + plan->vx[120].dot(d) + 0.5 * d.dot(plan->vxx[120] * d), 1e-12);
  q(0) = INFINITY;
  EXPECT_EQ(plan->Policy(3.2, q, u), Status::kInvalidInput);
}

TEST_F(PlanSampling, LipmReplanIsAllocationFree) {
  LipmModel::State x0;
  x0 << 0.01, 0.02, 0.0, 0.0;
  test_support::AllocationCounter counter;
  for (int i = 0; i < 10; ++i) {
    ASSERT_EQ(planner->MakePlan(plan->request, x0, *plan), Status::kOk);
    fw::planner::PlanSample<LipmModel> s;
    ASSERT_EQ(plan->Sample(2.5, s), Status::kOk);
  }
  EXPECT_EQ(counter.allocations(), 0);
}

TEST(FlywheelPlanner, FixedPointBalanceReducesToLqr) {
  // Thesis 5.3.2: balancing at a fixed point, the high level reduces to an LQR controller.
  auto planner = std::make_unique<fw::planner::FlywheelPlanner>();
  auto plan = std::make_unique<fw::planner::FlywheelPlanner::Plan>();
  fw::planner::PlanRequest r;
  r.horizon_s = 5.0;
  fw::planner::Footstep f;
  f.pos_m = fw::Vec3(0.0, 0.1, 0.0);
  ASSERT_EQ(r.footsteps.PushBack(f), Status::kOk);
  fw::planner::LipFlywheelModel::State x0(0.1, 0.0, 0.0, 0.0);
  fw::planner::DdpReport rep;
  ASSERT_EQ(planner->MakePlan(r, x0, *plan, &rep), Status::kOk);
  // The LQR-policy initial rollout is already optimal (P is a fixed point of the Riccati
  // recursion and X* is constant): DDP stops after its first backward pass.
  EXPECT_EQ(rep.iterations, 0);
  for (int t = 0; t <= plan->n_knots; t += 50) {
    EXPECT_LT((plan->k[t] - planner->ddp().terminal_k()).norm(),
              1e-9 * planner->ddp().terminal_k().norm());
    EXPECT_LT((plan->vxx[t] - planner->ddp().terminal_p()).norm(),
              1e-9 * planner->ddp().terminal_p().norm());
  }
  EXPECT_NEAR(plan->x[500](0), 0.1, 1e-3);  // coronal axis tracks foot y = 0.1
}

}  // namespace
