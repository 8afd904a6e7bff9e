// walk_timing_test.cc: step timing (thesis 6.1.1, Eq. 6.1) in the walking loop at 0.4 m/s for
// `make test`: a forward push re-times the swing (it lands measurably earlier than with the
// middle level off, and the walk goes on), a push that placement alone cannot absorb is
// recovered by placement + timing, and the unpushed walk with timing on stays a walk with its
// step times within what the README states. Ground truth from the plant (walk_run.h). 9 s each.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "tests/sim_host/walking/walk_run.h"

namespace fw::sim::walk_test {
namespace {

SimOptions TimedWalk(const char* middle, const char* push) {
  SimOptions o = WalkOptions(9.0);
  o.walk.speed_mps = 0.4;
  o.walk.middle = middle;
  if (push != nullptr) {
    PushSpec p;
    std::string error;
    EXPECT_TRUE(ParsePushSpec(push, &p, &error)) << error;
    o.pushes.push_back(p);
  }
  return o;
}

struct TimedRecord {
  WalkRecord rec;
  double first_touchdown_after_s = -1.0;  // the first actual touchdown after `after_s`
};

void RunTimed(const char* middle, const char* push, double after_s, TimedRecord* out) {
  std::string error;
  auto hook = [&](LockstepRunner& r) {
    const double td = r.controller().walking().gait().actual_touchdown_s();
    if (td > after_s && out->first_touchdown_after_s < 0.0) out->first_touchdown_after_s = td;
  };
  ASSERT_TRUE(RunWalk(TimedWalk(middle, push), &out->rec, &error, hook)) << error;
  const walking::WalkingStats& w = out->rec.walking;
  std::printf("[ %s, %s ] %s, %u steps, %.2f m; first touchdown after %.2f s at %.3f s; re-timed swings %u "
              "(re-plans %u, extra replans %u, largest move %.3f s)\n",
              middle, push != nullptr ? push : "no push", out->rec.figures.fell ? "fell" : "walked",
              out->rec.figures.steps, out->rec.figures.distance_m, after_s, out->first_touchdown_after_s,
              w.retimed_swings, w.swing_retimes, w.retime_replans, w.max_retime_s);
}


// 80 N s forward early in the left swing (t = 5.0 s, liftoff about 4.9 s): --middle off falls
// (README scan); timing alone brings the touchdown forward and walks on.
TEST(WalkTiming, AForwardPushMakesTheSwingLandEarlier) {
  const char* push = "t=5.0,body=pelvis,fx=800,dur=0.1";
  TimedRecord off, timing;
  RunTimed("off", push, 5.0, &off);
  RunTimed("timing", push, 5.0, &timing);
  EXPECT_TRUE(off.rec.figures.fell);
  ExpectWalksOnAfterPush(timing.rec);
  ASSERT_GT(off.first_touchdown_after_s, 5.0);
  ASSERT_GT(timing.first_touchdown_after_s, 5.0);
  EXPECT_LT(timing.first_touchdown_after_s, off.first_touchdown_after_s - 0.05)
      << "s: the pushed swing is shortened (timing_min_s 0.55 allows up to 0.15 s)";
  EXPECT_GT(timing.rec.walking.retimed_swings, 0u);
}

// From `make walk-push-grid` (README): falls with placement alone, walked through
// with placement + timing.
TEST(WalkTiming, PlacementAndTimingRecoverAPushThatPlacementAloneDoesNot) {
  const char* push = "t=5.0,body=pelvis,fy=800,dur=0.1";  // 80 N s to the left, early single support
  TimedRecord placement, both;
  RunTimed("placement", push, 5.0, &placement);
  RunTimed("all", push, 5.0, &both);
  EXPECT_TRUE(placement.rec.figures.fell);
  ExpectWalksOnAfterPush(both.rec);
}

// No push: the walk with placement + timing keeps walking with healthy figures; the chosen
// touchdowns move by at most ~0.1 s from the planned ones (README: the unpushed walk's steps
// shorten by about 40 ms on average, the CoM tracks the plan more closely).
TEST(WalkTiming, TheUnpushedWalkWithTimingStaysAWalk) {
  TimedRecord both;
  RunTimed("all", nullptr, 5.0, &both);
  ExpectWalksOnAfterPush(both.rec);
  EXPECT_GT(both.rec.figures.distance_m, 1.9) << "m by 9 s (off: 2.13 m)";
  EXPECT_LT(both.rec.figures.com_tracking_rms_m, 0.02) << "m";
  EXPECT_LT(both.rec.walking.max_retime_s, 0.12) << "s";
  EXPECT_LT(both.rec.figures.max_placement_error_m, 0.03) << "m";
}

}  // namespace
}  // namespace fw::sim::walk_test
