// stepping_controller_test.cc: the combined middle level: DDP-policy CoP clamped to the foot,
// the three strategies, the 6.1.1 timing window across ticks, and its failure statuses.
#include "firmware/middle/stepping_controller.h"

#include <gtest/gtest.h>

#include "tests/firmware/middle/middle_fixtures.h"
#include "tests/support/alloc_counter.h"

namespace {

using fw::Status;
using fw::Vec2;
using fw::middle::SteppingCommand;
using fw::middle::SteppingController;
using fw::middle::SteppingInput;
using fw::middle::SteppingStrategy;

class Stepping : public ::testing::Test {
 protected:
  void SetUp() override {
    walk = middle_test::MakePlannedWalk();
    in.plan = walk->plan.get();
    in.stance = walk->plan->request.footsteps[0];
    in.planned_next_xy_m = walk->plan->request.footsteps[1].pos_m.head<2>();
    in.planned_touchdown_s = 0.5;
    in.next_stance_s = 0.5;
    ctl.config.omega_radps = std::sqrt(9.81 / 0.88);
    ctl.BeginSwing(0.0, 0.5);
  }
  void At(double t) {
    in.now_s = t;
    fw::planner::PlanSample<fw::planner::LipmModel> s;
    ASSERT_EQ(walk->plan->Sample(t, s), Status::kOk);
    in.com = s.x;
  }
  std::unique_ptr<middle_test::PlannedWalk> walk;
  SteppingController ctl;
  SteppingInput in;
  SteppingCommand cmd;
};

TEST_F(Stepping, OnTheNominalTheCopIsThePlannedOneAndTheStepIsOnTime) {
  At(0.2);
  ASSERT_EQ(ctl.Update(in, cmd), Status::kOk);
  EXPECT_LT((cmd.cop_xy_m - walk->plan->u[20]).norm(), 1e-12);
  EXPECT_FALSE(cmd.cop_saturated);
  EXPECT_LT((cmd.foot_xy_m - Vec2(0.0, -0.17)).norm(), 0.02);
  EXPECT_NEAR(cmd.time_to_touchdown_s, 0.3, 0.05);
}

TEST_F(Stepping, PushedCopSaturatesAtTheFootEdge) {
  At(0.2);
  in.com(3) += 0.4;
  ASSERT_EQ(ctl.Update(in, cmd), Status::kOk);
  EXPECT_TRUE(cmd.cop_saturated);
  EXPECT_NEAR(cmd.cop_xy_m(1), 0.17 + 0.04, 1e-12);  // +-0.04 m across the foot
}

TEST_F(Stepping, StrategiesChangeOnlyWhatTheyOptimise) {
  At(0.2);
  in.com(3) += 0.3;
  ctl.config.strategy = SteppingStrategy::kPlacementOnly;
  ASSERT_EQ(ctl.Update(in, cmd), Status::kOk);
  EXPECT_NEAR(cmd.time_to_touchdown_s, 0.3, 1e-12);
  EXPECT_GT((cmd.foot_xy_m - Vec2(0.0, -0.17)).norm(), 0.05);

  ctl.config.strategy = SteppingStrategy::kTimingOnly;
  ctl.BeginSwing(0.0, 0.5);
  ASSERT_EQ(ctl.Update(in, cmd), Status::kOk);
  EXPECT_EQ(cmd.foot_xy_m, Vec2(0.0, -0.17));
  EXPECT_GE(cmd.time_to_touchdown_s, 0.25 - 1e-12);  // window around t_prev = 0.3
  EXPECT_LE(cmd.time_to_touchdown_s, 0.35 + 1e-12);

  ctl.config.strategy = SteppingStrategy::kPlacementAndTiming;
  ctl.BeginSwing(0.0, 0.5);
  ASSERT_EQ(ctl.Update(in, cmd), Status::kOk);
  EXPECT_GT((cmd.foot_xy_m - Vec2(0.0, -0.17)).norm(), 0.01);
}

TEST_F(Stepping, TimingWindowFollowsThePreviousOptimum) {
  ctl.config.strategy = SteppingStrategy::kTimingOnly;
  At(0.1);
  in.com(3) += 0.5;
  double prev_td = 0.5;
  for (int k = 0; k < 20; ++k) {
    in.now_s = 0.1 + 0.002 * k;
    ASSERT_EQ(ctl.Update(in, cmd), Status::kOk);
    EXPECT_LE(std::fabs(cmd.touchdown_s - prev_td), 0.05 + 1e-12) << k;
    prev_td = cmd.touchdown_s;
  }
}

TEST_F(Stepping, ReportsMissingPlanOrSwingAndBadState) {
  SteppingController fresh;
  At(0.2);
  EXPECT_EQ(fresh.Update(in, cmd), Status::kNotReady);  // no swing begun
  EXPECT_EQ(cmd.cop_xy_m, Vec2(0.0, 0.17));
  in.plan = nullptr;
  EXPECT_EQ(ctl.Update(in, cmd), Status::kNotReady);
  in.plan = walk->plan.get();
  in.com(1) = NAN;
  EXPECT_EQ(ctl.Update(in, cmd), Status::kInvalidInput);
  EXPECT_EQ(cmd.foot_xy_m, Vec2(0.0, -0.17));
  EXPECT_NEAR(cmd.time_to_touchdown_s, 0.3, 1e-12);
}

TEST_F(Stepping, UpdateIsAllocationFree) {
  test_support::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    At(0.002 * k);
    ASSERT_EQ(ctl.Update(in, cmd), Status::kOk);
  }
  EXPECT_EQ(counter.allocations(), 0);
}

}  // namespace
