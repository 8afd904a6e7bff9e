// gait_state_machine_test.cc: liftoff gated on stability (safety pause otherwise), touchdown
// from the foot force with arming and debouncing, early / late / missed touchdowns.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/walking/gait_state_machine.h"

namespace fw::walking {
namespace {

constexpr double kDt = 0.001;
constexpr double kLoad = 800.0;

// Runs ticks from t0 to t1 with the given forces and stability; returns the OR of the events.
std::uint32_t RunTicks(GaitStateMachine* g, double t0, double t1, double fz_left, double fz_right, bool stable = true,
                  double* event_t = nullptr, std::uint32_t watch = 0) {
  std::uint32_t all = 0;
  for (double t = t0; t < t1 - 1e-12; t += kDt) {
    GaitInput in;
    in.t_s = t;
    in.foot_fz_N = {fz_left, fz_right};
    in.stable = stable;
    const std::uint32_t e = g->Update(in);
    if ((e & watch) != 0 && event_t != nullptr && *event_t < 0) *event_t = t;
    all |= e;
  }
  return all;
}

TEST(GaitStateMachine, AStepOnScheduleLiftsOffAndTouchesDown) {
  GaitStateMachine g;
  ASSERT_EQ(g.Configure(GaitConfig{}), Status::kOk);
  ASSERT_EQ(g.Schedule(FootSide::kLeft, 0.2, 0.8), Status::kOk);
  EXPECT_EQ(g.phase(), GaitPhase::kDoubleSupport);
  double t_lo = -1;
  EXPECT_EQ(RunTicks(&g, 0.0, 0.25, kLoad, kLoad, true, &t_lo, kEventLiftoff), kEventLiftoff);
  EXPECT_NEAR(t_lo, 0.2, 1.5 * kDt);
  EXPECT_EQ(g.phase(), GaitPhase::kSwing);
  EXPECT_EQ(g.contact_plan()[0], false);
  EXPECT_EQ(g.contact_plan()[1], true);
  EXPECT_EQ(g.Schedule(FootSide::kRight, 1.0, 2.0), Status::kNotReady) << "cannot schedule while swinging";
  // Unloading takes a few ticks, then the foot is in the air; it lands at 0.795 s.
  RunTicks(&g, 0.25, 0.3, 300.0, kLoad);
  RunTicks(&g, 0.3, 0.795, 0.0, kLoad);
  EXPECT_EQ(g.phase(), GaitPhase::kSwing);
  double t_td = -1;
  const std::uint32_t e = RunTicks(&g, 0.795, 0.85, kLoad, kLoad, true, &t_td, kEventTouchdown);
  EXPECT_TRUE(e & kEventTouchdown);
  EXPECT_FALSE(e & kEventEarlyTouchdown);
  EXPECT_FALSE(e & kEventLate);
  EXPECT_NEAR(t_td, 0.795 + 2 * kDt, 1.5 * kDt) << "three ticks of load";
  EXPECT_EQ(g.phase(), GaitPhase::kStand);
  EXPECT_EQ(g.counters().steps, 1u);
  EXPECT_EQ(g.counters().late_touchdowns, 0u);
  EXPECT_NEAR(g.actual_touchdown_s(), t_td, 1e-12);
}

TEST(GaitStateMachine, UnstableAtLiftoffPausesInDoubleSupport) {
  GaitStateMachine g;
  ASSERT_EQ(g.Configure(GaitConfig{}), Status::kOk);
  ASSERT_EQ(g.Schedule(FootSide::kRight, 0.2, 0.8), Status::kOk);
  // Stable until 0.17 s, then a disturbance: stability has held only 0.03 s < 0.05 s at 0.2 s.
  RunTicks(&g, 0.0, 0.17, kLoad, kLoad, false);
  const std::uint32_t e = RunTicks(&g, 0.17, 0.3, kLoad, kLoad, true);
  EXPECT_EQ(e, kEventPause);
  EXPECT_EQ(g.phase(), GaitPhase::kPaused);
  EXPECT_EQ(g.counters().pauses, 1u);
  EXPECT_EQ(g.contact_plan()[0], true);
  EXPECT_EQ(g.contact_plan()[1], true);
  EXPECT_EQ(g.Schedule(FootSide::kRight, 0.4, 1.0), Status::kNotReady) << "paused until resumed";
  g.Resume();
  EXPECT_EQ(g.phase(), GaitPhase::kStand);
  EXPECT_EQ(g.Schedule(FootSide::kRight, 0.4, 1.0), Status::kOk);
  EXPECT_TRUE(RunTicks(&g, 0.3, 0.45, kLoad, kLoad, true) & kEventLiftoff);
}

TEST(GaitStateMachine, EarlyTouchdownSwitchesContactButNotTheUnloadingForce) {
  GaitStateMachine g;
  ASSERT_EQ(g.Configure(GaitConfig{}), Status::kOk);
  ASSERT_EQ(g.Schedule(FootSide::kLeft, 0.0, 0.6), Status::kOk);
  RunTicks(&g, -0.1, 0.01, kLoad, kLoad);  // stable for 0.1 s before the liftoff
  ASSERT_EQ(g.phase(), GaitPhase::kSwing);
  // Still loaded well into the swing (it has not left): not a touchdown, not armed.
  EXPECT_EQ(RunTicks(&g, 0.01, 0.35, kLoad, kLoad) & kEventTouchdown, 0u);
  RunTicks(&g, 0.35, 0.4, 0.0, kLoad);  // armed: off the ground after half the swing
  const std::uint32_t e = RunTicks(&g, 0.4, 0.45, kLoad, kLoad);
  EXPECT_TRUE(e & kEventTouchdown);
  EXPECT_TRUE(e & kEventEarlyTouchdown);
  EXPECT_EQ(g.counters().early_touchdowns, 1u);
  EXPECT_EQ(g.phase(), GaitPhase::kStand);
}

TEST(GaitStateMachine, LateTouchdownPushesDownThenDeclaresMissed) {
  GaitStateMachine g;
  GaitConfig c;
  c.max_late_s = 0.1;
  ASSERT_EQ(g.Configure(c), Status::kOk);
  ASSERT_EQ(g.Schedule(FootSide::kLeft, 0.0, 0.5), Status::kOk);
  RunTicks(&g, -0.1, 0.01, kLoad, kLoad);
  double t_late = -1;
  EXPECT_TRUE(RunTicks(&g, 0.01, 0.52, 0.0, kLoad, true, &t_late, kEventLate) & kEventLate);
  EXPECT_NEAR(t_late, 0.5, 1.5 * kDt);
  EXPECT_EQ(g.phase(), GaitPhase::kLateSwing);
  EXPECT_EQ(g.contact_plan()[0], false);
  // A touchdown 30 ms late: counted late, not missed.
  const std::uint32_t e = RunTicks(&g, 0.52, 0.56, kLoad, kLoad);
  EXPECT_TRUE(e & kEventTouchdown);
  EXPECT_FALSE(e & kEventMissed);
  EXPECT_EQ(g.counters().late_touchdowns, 1u);
  // Next step never lands: missed after max_late_s, double support assumed.
  ASSERT_EQ(g.Schedule(FootSide::kRight, 0.6, 1.0), Status::kOk);
  RunTicks(&g, 0.56, 0.61, kLoad, kLoad);
  double t_miss = -1;
  EXPECT_TRUE(RunTicks(&g, 0.61, 1.2, kLoad, 0.0, true, &t_miss, kEventMissed) & kEventMissed);
  EXPECT_NEAR(t_miss, 1.1, 1.5 * kDt);
  EXPECT_EQ(g.counters().missed_touchdowns, 1u);
  EXPECT_EQ(g.counters().steps, 2u);
  EXPECT_EQ(g.phase(), GaitPhase::kStand);
}

TEST(GaitStateMachine, BadScheduleAndConfigAreRejected) {
  GaitStateMachine g;
  EXPECT_EQ(g.Schedule(FootSide::kLeft, 0.0, 1.0), Status::kNotReady) << "unconfigured";
  GaitConfig bad;
  bad.touchdown_ticks = 0;
  EXPECT_EQ(g.Configure(bad), Status::kInvalidInput);
  ASSERT_EQ(g.Configure(GaitConfig{}), Status::kOk);
  EXPECT_EQ(g.Schedule(FootSide::kLeft, 1.0, 1.0), Status::kInvalidInput);
  EXPECT_EQ(g.Schedule(FootSide::kLeft, NAN, 1.0), Status::kInvalidInput);
  EXPECT_EQ(g.phase(), GaitPhase::kStand);
  // Non-finite forces are no contact.
  ASSERT_EQ(g.Schedule(FootSide::kLeft, 0.1, 0.3), Status::kOk);
  RunTicks(&g, 0.0, 0.2, NAN, kLoad);
  ASSERT_EQ(g.phase(), GaitPhase::kSwing);
  EXPECT_EQ(RunTicks(&g, 0.2, 0.28, NAN, kLoad) & kEventTouchdown, 0u);
  EXPECT_EQ(g.phase(), GaitPhase::kSwing);
}

// Step timing (6.1.1): a re-timed swing ends where it was moved to (earlier: late at the new
// time, not the old one; later: no late swing until the new time); refused outside a swing.
TEST(GaitStateMachine, RetimeMovesTheEndOfTheSingleSupport) {
  GaitStateMachine g;
  ASSERT_EQ(g.Configure(GaitConfig{}), Status::kOk);
  EXPECT_EQ(g.Retime(0.7), Status::kNotReady) << "not swinging";
  ASSERT_EQ(g.Schedule(FootSide::kLeft, 0.2, 0.8), Status::kOk);
  EXPECT_EQ(g.Retime(0.7), Status::kNotReady) << "double support";
  RunTicks(&g, 0.0, 0.21, kLoad, kLoad);
  ASSERT_EQ(g.phase(), GaitPhase::kSwing);
  EXPECT_EQ(g.Retime(0.2), Status::kInvalidInput) << "not after the liftoff";
  EXPECT_EQ(g.Retime(std::nan("")), Status::kInvalidInput);
  EXPECT_DOUBLE_EQ(g.touchdown_s(), 0.8);
  ASSERT_EQ(g.Retime(0.65), Status::kOk);
  EXPECT_DOUBLE_EQ(g.touchdown_s(), 0.65);
  double t_late = -1;
  RunTicks(&g, 0.21, 0.7, 0.0, kLoad, true, &t_late, kEventLate);
  EXPECT_NEAR(t_late, 0.65, 1.5 * kDt) << "late at the re-timed touchdown";
  EXPECT_EQ(g.Retime(0.9), Status::kNotReady) << "a late swing is not re-timed";
  // Landing now counts as a (late) touchdown of the re-timed step.
  const std::uint32_t e = RunTicks(&g, 0.7, 0.71, kLoad, kLoad);
  EXPECT_TRUE(e & kEventTouchdown);
  // Lengthened: no late swing before the new time, landing then is on time.
  ASSERT_EQ(g.Schedule(FootSide::kRight, 0.8, 1.4), Status::kOk);
  RunTicks(&g, 0.71, 0.81, kLoad, kLoad);
  ASSERT_EQ(g.phase(), GaitPhase::kSwing);
  ASSERT_EQ(g.Retime(1.6), Status::kOk);
  EXPECT_EQ(RunTicks(&g, 0.81, 1.595, kLoad, 0.0) & kEventLate, 0u);
  const std::uint32_t e2 = RunTicks(&g, 1.595, 1.61, kLoad, kLoad);
  EXPECT_TRUE(e2 & kEventTouchdown);
  EXPECT_FALSE(e2 & kEventEarlyTouchdown);
  EXPECT_EQ(g.counters().late_touchdowns, 1u) << "only the first one";
}

}  // namespace
}  // namespace fw::walking
