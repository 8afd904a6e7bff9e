// estimator_sim_test.cc: the state estimator against the ODE ground truth (hold-posture firmware
// in the loop, the estimator running alongside on the same SensorFrames): standing 10 s, swaying
// after pushes in four directions, and a CoM offset from heavier hands in the plant.
// The printed figures are the ones quoted in the README (estimation section).
#include <gtest/gtest.h>

#include "tests/sim_host/estimation/estimator_accuracy.h"

namespace fw::estimation::testing {
namespace {

EstimatorConfig DefaultConfig() {
  EstimatorConfig c;
  EXPECT_EQ(MakeDefaultEstimatorConfig(&c), Status::kOk);
  return c;
}

sim::PushSpec Push(double t, double fx, double fy) {
  sim::PushSpec p;
  p.t_s = t;
  p.dur_s = 0.2;
  p.body = "pelvis";
  p.force_N = Vec3(fx, fy, 0.0);
  return p;
}

TEST(EstimatorSim, StandingTenSeconds) {
  sim::SimOptions o;
  o.duration_s = 10.0;
  o.quiet = true;
  AccuracyFigures f;
  std::string error;
  ASSERT_TRUE(RunEstimatorAgainstTruth(o, DefaultConfig(), 1.0, &f, &error)) << error;
  PrintFigures("stand", f);
  EXPECT_GT(f.samples, 8900);
  EXPECT_EQ(f.invalid_ticks, 0);
  EXPECT_EQ(f.contact_changes, 0);  // double support throughout
  // Velocity: 10 mm/s RMS (measured about 5 mm/s; gyro bias x leg lever arm dominates).
  EXPECT_LT(f.vel_rms_norm_mps, 0.010);
  // Position drift: the estimate is anchored to the feet, so it drifts only by the feet's own
  // slide in the plant (ODE contact creep, about 5 mm in 10 s) plus 3 mm.
  EXPECT_LT(f.pos_drift_max_m, f.sole_travel_max_m + 0.003);
  // No model mismatch: CoM offset within 3 mm of the truth (about 0).
  EXPECT_LT((f.com_offset_end_m - f.com_offset_true_end_m).norm(), 0.003);
}

TEST(EstimatorSim, SwayingAfterPushes) {
  sim::SimOptions o;
  o.duration_s = 10.0;
  o.quiet = true;
  // 30 N s pushes at the pelvis, one per direction: the robot sways on its joint impedance.
  o.pushes = {Push(2.0, 0, 150), Push(4.0, 150, 0), Push(6.0, 0, -150), Push(8.0, -150, 0)};
  AccuracyFigures f;
  std::string error;
  ASSERT_TRUE(RunEstimatorAgainstTruth(o, DefaultConfig(), 1.0, &f, &error)) << error;
  PrintFigures("sway", f);
  EXPECT_EQ(f.invalid_ticks, 0);
  EXPECT_GT(f.true_travel_max_m, 0.01);  // it did sway
  EXPECT_LT(f.vel_rms_norm_mps, 0.020);
  EXPECT_LT(f.pos_drift_max_m, f.sole_travel_max_m + 0.005);
}

TEST(EstimatorSim, ComOffsetFromHeavierHands) {
  sim::SimOptions o;
  o.duration_s = 6.0;
  o.quiet = true;
  o.mass_scales = {{"l_hand", 4.0}, {"r_hand", 4.0}};  // +1.75 kg each, 3.5 kg in all (thesis 6.2.3)
  AccuracyFigures f;
  std::string error;
  ASSERT_TRUE(RunEstimatorAgainstTruth(o, DefaultConfig(), 1.0, &f, &error)) << error;
  PrintFigures("heavy hands", f);
  EXPECT_GT(f.com_offset_true_end_m.norm(), 0.005);  // the mismatch is visible
  // The estimate explains it within 3 mm.
  EXPECT_LT((f.com_offset_end_m - f.com_offset_true_end_m).norm(), 0.003);
}

}  // namespace
}  // namespace fw::estimation::testing
