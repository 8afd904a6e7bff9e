// step_adjuster_test.cc: the middle level of the walking loop on a real LIPM walk plan: on the
// plan it keeps the footstep and the touchdown time; a CoM error moves the foothold the way the
// LIPM says and to the minimum of Eq. 5.3 (checked against a brute-force grid over the foothold
// with Eq. 5.1-5.2 evaluated directly); the region bounds it; the answer is held between solves
// and on bad input; timing stays in its window; bad configurations are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "firmware/middle/lipm_transition.h"
#include "firmware/walking/step_adjuster.h"
#include "firmware/walking/walk_planner.h"

namespace fw::walking {
namespace {

constexpr double kHeight_m = 0.82;
constexpr double kDs_s = 0.1;

planner::PlanRequest Walk() {
  planner::PlanRequest r;
  r.t0_s = 1.0;
  r.horizon_s = 3.2;
  r.double_support_s = kDs_s;
  r.com_height_m = kHeight_m;
  for (int i = 0; i < 5; ++i) {
    planner::Footstep f;
    f.side = i % 2 == 0 ? planner::FootSide::kLeft : planner::FootSide::kRight;
    f.pos_m = Vec3(0.3 * i, i % 2 == 0 ? 0.11 : -0.11, 0.0);
    f.touchdown_s = 1.0 + 0.8 * i;
    (void)r.footsteps.PushBack(f);
  }
  return r;
}

struct Fixture {
  std::unique_ptr<WalkPlanner> planner = std::make_unique<WalkPlanner>();
  bool Make() {
    if (!Ok(planner->Configure(PlannerModel::kLipm, HandoffConfig{1, true}, planner::DdpConfig{}, 174.3, 9.81,
                               kHeight_m))) {
      return false;
    }
    Vec6 x0;
    x0 << 0.0, 0.11, kHeight_m, 0.0, 0.0, 0.0;
    return Ok(planner->Request(probe::Probe{}, 1, Walk(), x0, 0.0)) && planner->Update(2);
  }
  // The right foot's swing from the left stance (footsteps[0]) to footsteps[1] at t_s, the CoM
  // on the plan plus (dpos, dvel).
  StepAdjusterInput Input(double t_s, const Vec2& dpos, const Vec2& dvel) const {
    ComPlanPoint p;
    EXPECT_EQ(planner->Sample(t_s, &p), Status::kOk);
    StepAdjusterInput in;
    in.t_s = t_s;
    in.com << p.x_nom(0) + dpos.x(), p.x_nom(1) + dpos.y(), p.x_nom(3) + dvel.x(), p.x_nom(4) + dvel.y();
    in.stance_xy_m = Vec2(0.0, 0.11);
    in.stance_side = planner::FootSide::kLeft;
    in.planned_xy_m = Vec2(0.3, -0.11);
    in.planned_touchdown_s = 1.8;
    in.swing_liftoff_s = 1.0 + kDs_s;
    in.double_support_s = kDs_s;
    in.next_stance_s = 0.8 - kDs_s;
    in.omega_radps = std::sqrt(9.81 / kHeight_m);
    return in;
  }
};

// No smoothing (the optimum itself) unless a test asks for it.
MiddleLevelConfig Config(MiddleStrategy s) {
  MiddleLevelConfig c;
  c.strategy = s;
  c.max_rate_mps = 1e6;
  return c;
}

// Eq. 5.3 in the deviation form the adjuster uses, evaluated directly: the plan's state now and
// its stance anchor propagated with p*, against the estimate propagated with p.
double DirectCost(const WalkPlanner& planner, const StepAdjusterInput& in, const Vec2& p, double w) {
  ComPlanPoint now;
  (void)planner.Sample(in.t_s, &now);
  const Vec4 xp(now.x_nom(0), now.x_nom(1), now.x_nom(3), now.x_nom(4));
  const double ttd = in.planned_touchdown_s - in.t_s;
  Vec4 lo_nom = middle::LipmPropagate(in.omega_radps, xp, Vec2(0.0, 0.11), ttd);
  lo_nom.head<2>() += in.double_support_s * lo_nom.tail<2>();
  Vec4 lo = middle::LipmPropagate(in.omega_radps, in.com, in.stance_xy_m, ttd);
  lo.head<2>() += in.double_support_s * lo.tail<2>();
  double cost = w * (p - in.planned_xy_m).squaredNorm();
  for (int i = 1; i <= 5; ++i) {
    const double t = in.next_stance_s * i / 5.0;
    ComPlanPoint s;
    (void)planner.Sample(in.planned_touchdown_s + in.double_support_s + t, &s);
    Mat4 v;
    const int idx[4] = {0, 1, 3, 4};
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) v(r, c) = s.vxx(idx[r], idx[c]);
    }
    const Vec4 e = middle::LipmPropagate(in.omega_radps, lo, p, t) - middle::LipmPropagate(in.omega_radps, lo_nom, in.planned_xy_m, t);
    cost += e.dot(v * e);
  }
  return cost;
}

TEST(StepAdjuster, OnThePlanKeepsTheFootstepAndTheTouchdownTime) {
  Fixture f;
  ASSERT_TRUE(f.Make());
  for (MiddleStrategy s : {MiddleStrategy::kPlacement, MiddleStrategy::kPlacementAndTiming}) {
    StepAdjuster a;
    ASSERT_EQ(a.Configure(Config(s)), Status::kOk);
    a.BeginSwing(1.1, 1.8, Vec2(0.3, -0.11));
    StepAdjusterOutput out;
    ASSERT_EQ(a.Update(*f.planner, f.Input(1.3, Vec2::Zero(), Vec2::Zero()), &out), Status::kOk);
    EXPECT_TRUE(out.solved);
    EXPECT_LT(out.adjustment_m.norm(), 1e-3) << "m, " << MiddleStrategyName(s);
    EXPECT_NEAR(out.touchdown_s, 1.8, 5e-3) << "s, " << MiddleStrategyName(s);
  }
}

TEST(StepAdjuster, ACoMErrorMovesTheFootholdToTheMinimumOfEq53) {
  Fixture f;
  ASSERT_TRUE(f.Make());
  StepAdjuster a;
  ASSERT_EQ(a.Configure(Config(MiddleStrategy::kPlacement)), Status::kOk);
  struct Case {
    Vec2 dvel;
    Vec2 sign;  // expected sign of the adjustment per axis (0: not checked)
  };
  const Case cases[] = {{Vec2(0.15, 0.0), Vec2(1, 0)},   // faster forward: a longer step
                        {Vec2(-0.15, 0.0), Vec2(-1, 0)},  // slower: shorter
                        {Vec2(0.0, -0.1), Vec2(0, -1)}};  // towards the swing side: wider
  for (const Case& c : cases) {
    a.BeginSwing(1.1, 1.8, Vec2(0.3, -0.11));
    const StepAdjusterInput in = f.Input(1.3, Vec2::Zero(), c.dvel);
    StepAdjusterOutput out;
    ASSERT_EQ(a.Update(*f.planner, in, &out), Status::kOk);
    for (int k = 0; k < 2; ++k) {
      if (c.sign(k) != 0.0) {
        EXPECT_GT(c.sign(k) * out.adjustment_m(k), 0.02) << "axis " << k;
      }
    }
    // Brute force over a 2 mm grid around the answer: nothing cheaper.
    const double w = MiddleLevelConfig{}.placement_weight;
    const double best = DirectCost(*f.planner, in, out.foot_xy_m, w);
    for (int i = -20; i <= 20; ++i) {
      for (int j = -20; j <= 20; ++j) {
        const Vec2 p = out.foot_xy_m + 0.002 * Vec2(i, j);
        // Only footholds the adjuster may choose: the region (left stance at (0, 0.11)) and
        // the adjustment cap.
        const bool allowed = p.x() >= -0.35 && p.x() <= 0.5 && p.y() >= 0.11 - 0.5 && p.y() <= 0.11 - 0.18 &&
                             (p - in.planned_xy_m).norm() <= MiddleLevelConfig{}.max_adjustment_m;
        if (!allowed) continue;
        EXPECT_GE(DirectCost(*f.planner, in, p, w), best - 1e-9 * (1.0 + best)) << p.transpose();
      }
    }
  }
}

TEST(StepAdjuster, TheRegionBoundsTheFoothold) {
  Fixture f;
  ASSERT_TRUE(f.Make());
  StepAdjuster a;
  MiddleLevelConfig c = Config(MiddleStrategy::kPlacement);
  c.max_adjustment_m = 10.0;
  ASSERT_EQ(a.Configure(c), Status::kOk);
  a.BeginSwing(1.1, 1.8, Vec2(0.3, -0.11));
  StepAdjusterOutput out;
  ASSERT_EQ(a.Update(*f.planner, f.Input(1.3, Vec2::Zero(), Vec2(3.0, -3.0)), &out), Status::kOk);
  // Stance left at (0, 0.11), yaw 0: x in [-0.35, 0.5], y in [0.11 - 0.5, 0.11 - 0.18].
  EXPECT_NEAR(out.foot_xy_m.x(), 0.5, 1e-6);
  EXPECT_NEAR(out.foot_xy_m.y(), 0.11 - 0.5, 1e-6);
}

TEST(StepAdjuster, HoldsBetweenSolvesAndOnBadInput) {
  Fixture f;
  ASSERT_TRUE(f.Make());
  StepAdjuster a;
  MiddleLevelConfig c = Config(MiddleStrategy::kPlacement);
  c.period_ticks = 10;
  ASSERT_EQ(a.Configure(c), Status::kOk);
  a.BeginSwing(1.1, 1.8, Vec2(0.3, -0.11));
  StepAdjusterOutput first, out;
  ASSERT_EQ(a.Update(*f.planner, f.Input(1.3, Vec2::Zero(), Vec2(0.1, 0.0)), &first), Status::kOk);
  EXPECT_TRUE(first.solved);
  for (int k = 1; k < 10; ++k) {
    ASSERT_EQ(a.Update(*f.planner, f.Input(1.3 + 1e-3 * k, Vec2::Zero(), Vec2(0.3, 0.0)), &out), Status::kOk);
    EXPECT_FALSE(out.solved);
    EXPECT_EQ(out.foot_xy_m, first.foot_xy_m);
  }
  StepAdjusterInput bad = f.Input(1.31, Vec2::Zero(), Vec2::Zero());
  bad.com(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(a.Update(*f.planner, bad, &out), Status::kInvalidInput);
  EXPECT_TRUE(out.solved);
  EXPECT_EQ(out.foot_xy_m, first.foot_xy_m) << "the last good answer";
  EXPECT_EQ(a.failures(), 1u);
  // At the start of a swing with a failure: the footstep itself.
  a.BeginSwing(1.1, 1.8, Vec2(0.3, -0.11));
  EXPECT_EQ(a.Update(*f.planner, bad, &out), Status::kInvalidInput);
  EXPECT_EQ(out.foot_xy_m, Vec2(0.3, -0.11));
  EXPECT_EQ(out.touchdown_s, 1.8);
  // Off: nothing runs.
  StepAdjuster off;
  ASSERT_EQ(off.Configure(Config(MiddleStrategy::kOff)), Status::kOk);
  EXPECT_EQ(off.Update(*f.planner, f.Input(1.3, Vec2::Zero(), Vec2::Zero()), &out), Status::kNotReady);
}

TEST(StepAdjuster, TheFootholdMovesAtMostAtItsRateAndFreezesBeforeTouchdown) {
  Fixture f;
  ASSERT_TRUE(f.Make());
  StepAdjuster a;
  MiddleLevelConfig c = Config(MiddleStrategy::kPlacement);
  c.max_rate_mps = 0.5;
  ASSERT_EQ(a.Configure(c), Status::kOk);
  a.BeginSwing(1.1, 1.8, Vec2(0.3, -0.11));
  StepAdjusterOutput out;
  Vec2 prev = Vec2::Zero();
  double t = 1.1;
  for (int k = 0; k < 100; ++k) {
    t = 1.101 + 1e-3 * k;
    ASSERT_EQ(a.Update(*f.planner, f.Input(t, Vec2::Zero(), Vec2(0.3, 0.0)), &out), Status::kOk);
    EXPECT_LE((out.adjustment_m - prev).norm(), 0.5e-3 + 1e-12) << "m per 1 ms tick at 0.5 m/s";
    prev = out.adjustment_m;
  }
  EXPECT_GT(out.adjustment_m.x(), 0.04) << "still moving forward";
  // Within freeze_s (0.1 s) of the planned touchdown: held, whatever the estimate says.
  ASSERT_EQ(a.Update(*f.planner, f.Input(1.75, Vec2::Zero(), Vec2(-0.3, 0.0)), &out), Status::kOk);
  EXPECT_FALSE(out.solved);
  EXPECT_EQ(out.adjustment_m, prev);
}

TEST(StepAdjuster, TimingStaysInItsWindowAndSpeedsUpAFallingStep) {
  Fixture f;
  ASSERT_TRUE(f.Make());
  StepAdjuster a;
  ASSERT_EQ(a.Configure(Config(MiddleStrategy::kTiming)), Status::kOk);
  a.BeginSwing(1.1, 1.8, Vec2(0.3, -0.11));
  StepAdjusterOutput out;
  double prev = 1.8;
  for (int k = 0; k < 5; ++k) {
    const double t = 1.3 + 0.01 * k;
    ASSERT_EQ(a.Update(*f.planner, f.Input(t, Vec2::Zero(), Vec2(0.0, -0.15)), &out), Status::kOk);
    EXPECT_EQ(out.adjustment_m, Vec2::Zero()) << "timing only: the footstep";
    EXPECT_LE(std::fabs(out.touchdown_s - prev), 0.05 + 1e-9) << "s, the 6.1.1 window per solve";
    EXPECT_GE(out.touchdown_s, 1.1 + 0.3 - 1e-9);
    EXPECT_LE(out.touchdown_s, 1.8 + 0.3 + 1e-9);
    prev = out.touchdown_s;
  }
  EXPECT_NE(out.touchdown_s, 1.8) << "a CoM error re-times the step";
}

TEST(StepAdjuster, BadConfigurationsAreRefused) {
  StepAdjuster a;
  MiddleLevelConfig c;
  EXPECT_EQ(ValidateMiddleLevelConfig(c), Status::kOk);
  c.period_ticks = 0;
  EXPECT_EQ(a.Configure(c), Status::kInvalidInput);
  c = MiddleLevelConfig{};
  c.region.lateral_min_m = 0.6;
  EXPECT_EQ(ValidateMiddleLevelConfig(c), Status::kInvalidInput);
  c = MiddleLevelConfig{};
  c.placement_weight = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ValidateMiddleLevelConfig(c), Status::kInvalidInput);
  c = MiddleLevelConfig{};
  c.strategy = static_cast<MiddleStrategy>(9);
  EXPECT_EQ(ValidateMiddleLevelConfig(c), Status::kInvalidInput);
}

}  // namespace
}  // namespace fw::walking
