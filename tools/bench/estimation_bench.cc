// estimation_bench.cc: cost of one state-estimator tick (double and single support) and of the
// start-up gain design, on a standing robot's sensor frame made with the model's kinematics.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "firmware/behaviour/standing_posture.h"
#include "firmware/estimation/state_estimator.h"

namespace {

using fw::RobotModel;

fw::hal::SensorFrame StandingFrame(double left_share) {
  fw::behaviour::HoldPostureConfig hold;
  (void)fw::behaviour::MakeStandingHoldConfig(&hold);
  fw::Vec<RobotModel::kNq> q = fw::model::NeutralConfiguration<RobotModel>();
  q(2) = 0.9;
  for (int j = 0; j < RobotModel::kNumJoints; ++j) q(7 + j) = hold.q_nominal_rad[static_cast<std::size_t>(j)];
  auto dyn = std::make_unique<fw::RobotDynamics>();
  (void)dyn->ComputeKinematics(q);
  fw::hal::SensorFrame f;
  f.num_joints = RobotModel::kNumJoints;
  for (int j = 0; j < RobotModel::kNumJoints; ++j) {
    auto& m = f.joints[static_cast<std::size_t>(j)];
    m.q_rad = q(7 + j);
    m.qd_radps = 0.01 * std::sin(j);
    m.freshness.valid = true;
    m.freshness.stale = false;
  }
  f.imu.accel_mps2 = {0.0, 0.0, 9.81};
  f.imu.gyro_radps = {0.001, -0.002, 0.0005};
  f.imu.freshness = {true, false, 0};
  const double share[2] = {left_share, 1.0 - left_share};
  for (int foot = 0; foot < 2; ++foot) {
    auto& w = f.foot_wrench[static_cast<std::size_t>(foot)];
    w.force_N = {0.0, 0.0, share[foot] * RobotModel::kTotalMass_kg * 9.81};
    w.torque_Nm = {1.0, -2.0, 0.0};
    w.freshness = {true, false, 0};
  }
  return f;
}

void RunTicks(benchmark::State& state, double left_share) {
  static fw::estimation::StateEstimator est;
  fw::estimation::EstimatorConfig cfg;
  (void)fw::estimation::MakeDefaultEstimatorConfig(&cfg);
  (void)est.Configure(cfg);
  fw::hal::SensorFrame f = StandingFrame(left_share);
  fw::estimation::EstimatorOutput out;
  fw::hal::TimeNs t = 0;
  for (int k = 0; k < 100; ++k) {  // past initialisation and contact detection
    f.t_ns = t += 1000000;
    est.Step(f, &out);
  }
  for (auto _ : state) {
    f.t_ns = t += 1000000;
    est.Step(f, &out);
    benchmark::DoNotOptimize(out.q.data());
  }
  state.counters["contact"] = static_cast<double>(static_cast<int>(out.contact));
}

void BM_EstimatorTickDoubleSupport(benchmark::State& state) { RunTicks(state, 0.5); }
BENCHMARK(BM_EstimatorTickDoubleSupport);

void BM_EstimatorTickSingleSupport(benchmark::State& state) { RunTicks(state, 1.0); }
BENCHMARK(BM_EstimatorTickSingleSupport);

// Start-up: Butterworth designs, the three pelvis gains and the CoM offset gain (doubling Riccati).
void BM_EstimatorConfigure(benchmark::State& state) {
  static fw::estimation::StateEstimator est;
  fw::estimation::EstimatorConfig cfg;
  (void)fw::estimation::MakeDefaultEstimatorConfig(&cfg);
  for (auto _ : state) benchmark::DoNotOptimize(est.Configure(cfg));
}
BENCHMARK(BM_EstimatorConfigure);

}  // namespace

BENCHMARK_MAIN();
