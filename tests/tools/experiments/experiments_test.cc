// experiments_test.cc: the reduced-model experiments' outcomes (thesis Fig. 5.1, 6.1, 5.9):
// the walk-in-place push recovers with the two-step pattern, combining step timing and foot
// placement enlarges the basin of attraction, and the flywheel QP recovers pushes that DDP's
// clamped policy does not.
#include <gtest/gtest.h>

#include <cmath>

#include "tools/experiments/experiment_suite.h"

namespace {

using namespace experiments;

TEST(WalkPushExperiment, RecoversWithTheTwoStepPattern) {
  const WalkPushResult r = RunWalkPush({});
  EXPECT_FALSE(r.fell);
  EXPECT_TRUE(r.cop_saturated_after_push);
  // First step: the right foot as close as allowed to the left one (0.17 m, 5.2.1).
  EXPECT_NEAR(r.first_step_width_m, 0.17, 1e-9);
  // Second: a large left side step (nominal 0.34 m).
  EXPECT_GT(r.second_step_width_m, 0.5);
  EXPECT_LE(r.second_step_width_m, 0.6 + 1e-9);
  EXPECT_GE(r.steps_to_recover, 1);
  EXPECT_LE(r.steps_to_recover, 6);
  EXPECT_TRUE(r.pass) << WalkPushSummary(r);
}

TEST(WalkPushExperiment, WithoutThePushTheGaitStaysPeriodic) {
  WalkPushOptions o;
  o.push_dv_mps = 0.0;
  const WalkPushResult r = RunWalkPush(o);
  ASSERT_GE(r.steps.size(), 15u);
  for (std::size_t i = 2; i < r.steps.size(); ++i) {
    EXPECT_NEAR(std::fabs(r.steps[i].offset_m(1)), r.nominal_step_width_m, 0.005) << i;
    EXPECT_NEAR(r.steps[i].duration_s, 0.5, 1e-9);
  }
  EXPECT_EQ(r.steps_to_recover, 0);
}

TEST(BasinExperiment, CombiningTimingAndPlacementRecoversStrictlyMore) {
  SuiteOptions o;
  o.basin_phase_points = 5;  // coarse grid (the tool uses 20 x 41)
  o.basin_dv_points = 9;
  const BasinSet b = RunBasins(o);
  for (int g = 0; g < 2; ++g) {
    for (int s = 0; s < 3; ++s) {
      EXPECT_TRUE(b.maps[g][s].warmup_periodic) << g << s;
      // No perturbation: already on the cycle (the middle magnitude is 0).
      for (int i = 0; i < o.basin_phase_points; ++i) {
        EXPECT_EQ(b.maps[g][s].steps[static_cast<std::size_t>(i * o.basin_dv_points + 4)], 0);
      }
    }
    EXPECT_GT(b.maps[g][2].recovered_fraction, b.maps[g][0].recovered_fraction) << "gait " << g;
    EXPECT_GT(b.maps[g][2].recovered_fraction, b.maps[g][1].recovered_fraction) << "gait " << g;
  }
  EXPECT_TRUE(b.pass) << BasinSummary(b, o);
}

TEST(FlywheelPushExperiment, QpRecoversBothPushesAndDdpFailsSideways) {
  SuiteOptions o;
  const FlywheelSet f = RunFlywheels(o);
  for (int axis = 0; axis < 2; ++axis) {
    const FlywheelPushResult& qp = f.runs[axis][1];
    EXPECT_TRUE(qp.recovered) << "axis " << axis;
    EXPECT_EQ(qp.qp_failures, 0);
    EXPECT_LE(qp.max_abs_angle_rad, o.flywheel_angle_max_rad + 1e-6);
    const double half = axis == 0 ? 0.12 : 0.04;
    for (const FlywheelTick& t : qp.ticks) {
      ASSERT_LE(std::fabs(t.u(0)), half + 1e-9);
      ASSERT_LE(std::fabs(t.u(1)), o.flywheel_torque_max_Nm + 1e-9);
    }
  }
  EXPECT_FALSE(f.runs[1][0].recovered);
  EXPECT_TRUE(f.runs[1][0].fell);
  EXPECT_TRUE(f.pass) << FlywheelSummary(f, o);
}

}  // namespace
