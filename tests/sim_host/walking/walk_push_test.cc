// walk_push_test.cc: push recovery while walking at 0.4 m/s (thesis 5.2) for `make test`: a
// lateral and a sagittal 0.1 s pelvis push that make the walk fall with `--middle off` are
// recovered with the foot placement middle level (`--middle placement`), which walks on
// afterwards. Physical outcomes from the plant's ground truth (walk_run.h). About 10 s.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "tests/sim_host/walking/walk_run.h"

namespace fw::sim::walk_test {
namespace {

// 9 s: the walk starts about 2.6 s in (stand blend, first transfer); t = 5.0 s is early in the
// left foot's second swing (right stance) in every run (the runs are equal up to the push).
SimOptions PushedWalk(const char* middle, const char* push) {
  SimOptions o = WalkOptions(9.0);
  o.walk.speed_mps = 0.4;
  o.walk.middle = middle;
  PushSpec p;
  std::string error;
  EXPECT_TRUE(ParsePushSpec(push, &p, &error)) << error;
  o.pushes.push_back(p);
  return o;
}

struct Pair {
  WalkRecord off, placement;
};

void RunPair(const char* push, Pair* out) {
  std::string error;
  ASSERT_TRUE(RunWalk(PushedWalk("off", push), &out->off, &error)) << error;
  ASSERT_TRUE(RunWalk(PushedWalk("placement", push), &out->placement, &error)) << error;
  std::printf("[ %s ] off: %s after %u steps; placement: %s, %u steps, %.2f m\n", push,
              out->off.figures.fell ? "fell" : "walked", out->off.figures.steps,
              out->placement.figures.fell ? "fell" : "walked", out->placement.figures.steps,
              out->placement.figures.distance_m);
}


// Magnitudes: README "Push recovery while walking" (the scan over 300-700 N at t = 5.0 / 5.3 s).
TEST(WalkPush, LateralPushTowardsTheStanceFootIsRecoveredByFootPlacement) {
  Pair r;
  RunPair("t=5.0,body=pelvis,fy=-500,dur=0.1", &r);
  EXPECT_TRUE(r.off.figures.fell) << "50 N s to the right during the right stance: falls without the middle level";
  ExpectWalksOnAfterPush(r.placement);
}

TEST(WalkPush, SagittalPushIsRecoveredByFootPlacement) {
  Pair r;
  RunPair("t=5.0,body=pelvis,fx=800,dur=0.1", &r);
  EXPECT_TRUE(r.off.figures.fell) << "80 N s forward: falls without the middle level";
  ExpectWalksOnAfterPush(r.placement);
}

}  // namespace
}  // namespace fw::sim::walk_test
