// step_timing_test.cc: the Eq. 6.1 time search against a dense brute-force scan, its 6.1.1
// bounds, fixed budget, and the fixed-timing / fixed-placement special cases.
#include "firmware/middle/step_timing.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/firmware/middle/middle_fixtures.h"
#include "tests/support/alloc_counter.h"

namespace {

using fw::Status;
using fw::Vec2;
using fw::middle::FootPlacementOutput;
using fw::middle::FootPlacementQp;
using fw::middle::StepTimingInput;
using fw::middle::StepTimingOptimizer;
using fw::middle::StepTimingOutput;

class StepTiming : public ::testing::Test {
 protected:
  void SetUp() override {
    walk = middle_test::MakePlannedWalk();
    fw::planner::PlanSample<fw::planner::LipmModel> s;
    ASSERT_EQ(walk->plan->Sample(0.1, s), Status::kOk);
    auto& p = in.placement;
    p.com = s.x;
    p.stance_xy_m = Vec2(0.0, 0.17);
    p.stance_side = fw::planner::FootSide::kLeft;
    p.time_to_touchdown_s = 0.4;
    p.planned_xy_m = Vec2(0.0, -0.17);
    p.omega_radps = std::sqrt(9.81 / 0.88);
    p.region.forward_min_m = -1.0;  // 6.1.1 bounds
    p.region.forward_max_m = 1.0;
    p.samples = &walk->samples;
  }
  // Minimum over a dense scan of t of the inner problem (QP, or fixed p).
  double ScanMinimum(const StepTimingInput& r, double* t_best) {
    FootPlacementQp qp;
    FootPlacementOutput o;
    double best = INFINITY;
    for (int i = 0; i <= 4000; ++i) {
      auto p = r.placement;
      p.time_to_touchdown_s = r.bounds.min_s + (r.bounds.max_s - r.bounds.min_s) * i / 4000.0;
      const Vec2 fixed = fw::middle::ProjectIntoRegion(p.region, p.stance_xy_m, p.stance_yaw_rad,
                                                       p.stance_side, p.planned_xy_m);
      const Status st = r.optimise_placement ? qp.Solve(p, o) : qp.Evaluate(p, fixed, o);
      EXPECT_EQ(st, Status::kOk);
      if (o.cost < best) {
        best = o.cost;
        *t_best = p.time_to_touchdown_s;
      }
    }
    return best;
  }
  std::unique_ptr<middle_test::PlannedWalk> walk;
  StepTimingInput in;
  StepTimingOptimizer opt;
  StepTimingOutput out;
};

TEST(StepTimingBounds, FollowSection611) {
  auto b = fw::middle::StepTimingBounds(0.5);
  EXPECT_DOUBLE_EQ(b.min_s, 0.45);
  EXPECT_DOUBLE_EQ(b.max_s, 0.55);
  b = fw::middle::StepTimingBounds(0.02);
  EXPECT_DOUBLE_EQ(b.min_s, 0.0);
  EXPECT_DOUBLE_EQ(b.max_s, 0.07);
  b = fw::middle::StepTimingBounds(1.98);
  EXPECT_DOUBLE_EQ(b.max_s, 2.0);
}

TEST_F(StepTiming, FindsTheScanMinimumWithinTheBudgetForPushes) {
  for (double push : {0.0, 0.25, -0.25, 0.5}) {
    for (bool placement : {true, false}) {
      StepTimingInput r = in;
      r.placement.com(3) += push;
      r.bounds = {0.0, 0.8};  // a wide window to make the search non-trivial
      r.optimise_placement = placement;
      ASSERT_EQ(opt.Solve(r, out), Status::kOk);
      double t_scan = 0.0;
      const double best = ScanMinimum(r, &t_scan);
      EXPECT_LE(out.evaluations, fw::middle::kTimingMaxEvaluations);
      EXPECT_GE(out.time_to_touchdown_s, 0.0);
      EXPECT_LE(out.time_to_touchdown_s, 0.8);
      // The scan resolution is 0.2 ms; allow its quadratic cost error.
      EXPECT_LE(out.placement.cost, best * (1.0 + 1e-6) + 1e-9)
          << "push " << push << " placement " << placement << " t " << out.time_to_touchdown_s
          << " scan t " << t_scan;
    }
  }
}

TEST_F(StepTiming, StaysInsideTheWindowAndTimingOnlyKeepsThePlannedFoothold) {
  in.bounds = fw::middle::StepTimingBounds(0.4);
  in.optimise_placement = false;
  in.placement.com(3) += 0.4;
  ASSERT_EQ(opt.Solve(in, out), Status::kOk);
  EXPECT_GE(out.time_to_touchdown_s, 0.35);
  EXPECT_LE(out.time_to_touchdown_s, 0.45);
  EXPECT_EQ(out.placement.foot_xy_m, Vec2(0.0, -0.17));
}

TEST_F(StepTiming, WithoutTimingItIsTheFootPlacementQp) {
  in.optimise_timing = false;
  in.bounds = fw::middle::StepTimingBounds(0.4);
  ASSERT_EQ(opt.Solve(in, out), Status::kOk);
  FootPlacementQp qp;
  FootPlacementOutput o;
  ASSERT_EQ(qp.Solve(in.placement, o), Status::kOk);
  EXPECT_EQ(out.evaluations, 1);
  EXPECT_DOUBLE_EQ(out.time_to_touchdown_s, 0.4);
  EXPECT_LT((out.placement.foot_xy_m - o.foot_xy_m).norm(), 1e-15);
}

TEST_F(StepTiming, BadBoundsAreRejectedWithASafeAnswer) {
  in.bounds = {0.5, 0.2};
  EXPECT_EQ(opt.Solve(in, out), Status::kInvalidInput);
  in.bounds = {0.1, NAN};
  EXPECT_EQ(opt.Solve(in, out), Status::kInvalidInput);
  EXPECT_TRUE(out.placement.foot_xy_m.allFinite());
  EXPECT_DOUBLE_EQ(out.time_to_touchdown_s, 0.4);
}

TEST_F(StepTiming, SearchIsAllocationFree) {
  in.bounds = fw::middle::StepTimingBounds(0.4);
  test_support::AllocationCounter counter;
  for (int i = 0; i < 200; ++i) {
    in.placement.com(3) = 0.002 * i;
    ASSERT_EQ(opt.Solve(in, out), Status::kOk);
  }
  EXPECT_EQ(counter.allocations(), 0);
}

}  // namespace
