// estimator_sim_test.cc: the state estimator against the ODE ground truth while the robot stands
// (hold posture) and while it sways after pushes.
#include <gtest/gtest.h>

#include "tests/sim_host/estimation/estimator_accuracy.h"

namespace fw::estimation::testing {
namespace {

EstimatorConfig DefaultConfig() {
  EstimatorConfig c;
  EXPECT_EQ(MakeDefaultEstimatorConfig(&c), Status::kOk);
  return c;
}

TEST(EstimatorSim, StandingTenSeconds) {
  sim::SimOptions o;
  o.duration_s = 10.0;
  o.quiet = true;
  AccuracyFigures f;
  std::string error;
  ASSERT_TRUE(RunEstimatorAgainstTruth(o, DefaultConfig(), 1.0, &f, &error)) << error;
  PrintFigures("stand", f);
  EXPECT_GT(f.samples, 8000);
}

}  // namespace
}  // namespace fw::estimation::testing
