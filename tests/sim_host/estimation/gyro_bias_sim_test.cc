// gyro_bias_sim_test.cc: the estimator's gyro bias (firmware/estimation/gyro_bias.h) on the
// simulated robot against the simulated IMU's own bias (ground truth): the drawn one and a seeded
// --imu-gyro-bias while standing under whole-body balance (the pelvis sways), and held while the
// robot walks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sim_host/lockstep_runner.h"

namespace fw::sim {
namespace {

struct BiasRun {
  Vec3 estimate = Vec3::Zero(), truth = Vec3::Zero();
  bool valid = false;
  int moving_ticks = 0;          // ticks with a valid estimate and no running window
  double max_change_moving = 0.0;  // largest change of the estimate over such a tick, rad/s
};

BiasRun RunSim(const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"sim", "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  SimOptions o;
  std::string error, help;
  BiasRun b;
  EXPECT_EQ(ParseSimArgs(static_cast<int>(argv.size()), argv.data(), &o, &error, &help), 0) << error;
  LockstepRunner r;
  EXPECT_TRUE(r.Init(o, &error)) << error;
  if (!error.empty()) return b;
  Vec3 prev = Vec3::Zero();
  bool prev_valid = false;
  while (!r.finished()) {
    r.Tick();
    const estimation::GyroBiasOutput& g = r.controller().estimate().gyro_bias;
    if (g.valid && prev_valid && !g.still) {
      ++b.moving_ticks;
      b.max_change_moving = std::fmax(b.max_change_moving, (g.bias_imu_radps - prev).cwiseAbs().maxCoeff());
    }
    prev = g.bias_imu_radps;
    prev_valid = g.valid;
  }
  b.estimate = prev;
  b.valid = prev_valid;
  b.truth = r.devices().imus().at(0).gyro_bias_radps();
  std::printf("%s: estimate (%.6f %.6f %.6f) truth (%.6f %.6f %.6f) rad/s, %d held ticks\n", extra[1].c_str(),
              b.estimate.x(), b.estimate.y(), b.estimate.z(), b.truth.x(), b.truth.y(), b.truth.z(), b.moving_ticks);
  return b;
}

// Standing 8 s under balance (windows from ~0.5 s on): the drawn bias (sigma 1e-3 rad/s) within
// 2e-4 rad/s per axis, a seeded 1e-2 rad/s bias within 6e-4 rad/s (measured: 1.0e-4 and 3.9e-4,
// the largest on z: the biased yaw rate makes the balance controller twist the robot on its soft
// ODE contacts, a rotation the leg kinematics do not see).
TEST(GyroBiasSim, StandingEstimatesTheImuBias) {
  const BiasRun drawn = RunSim({"--scenario", "stand", "--duration", "8"});
  ASSERT_TRUE(drawn.valid);
  EXPECT_GT(drawn.truth.norm(), 5e-4) << "the drawn bias is not negligible";
  EXPECT_LT((drawn.estimate - drawn.truth).cwiseAbs().maxCoeff(), 2e-4);
  const BiasRun seeded = RunSim({"--scenario", "stand", "--duration", "8", "--imu-gyro-bias", "0.01,-0.02,0.005"});
  ASSERT_TRUE(seeded.valid);
  EXPECT_NEAR(seeded.truth.y() - drawn.truth.y(), -0.02, 1e-12) << "the seed adds to the drawn bias";
  EXPECT_LT((seeded.estimate - seeded.truth).cwiseAbs().maxCoeff(), 6e-4);
}

// Walking from 4 s: single support ends the window; the estimate from the standing start is held.
TEST(GyroBiasSim, HeldWhileWalking) {
  const BiasRun walk = RunSim({"--scenario", "walk", "--duration", "7", "--walk-start", "4", "--imu-gyro-bias", "0.01,0,0"});
  ASSERT_TRUE(walk.valid);
  EXPECT_GT(walk.moving_ticks, 500);
  EXPECT_EQ(walk.max_change_moving, 0.0);
  EXPECT_LT((walk.estimate - walk.truth).cwiseAbs().maxCoeff(), 1e-3) << "from a ~2.5 s window (measured 6.4e-4)";
}

}  // namespace
}  // namespace fw::sim
