// delay_predictor_bench.cc: cost of the fixed-delay prediction (thesis 6.2.4) per controller tick
// for T = 1, 2, 4, 8 in double support (standing state, recorded standing-like commands), and
// of one contact-consistent forward dynamics solve (Eq. 6.7), beside BM_BaselineCholesky48.
#include <benchmark/benchmark.h>

#include <cmath>

#include "firmware/behaviour/standing_posture.h"
#include "firmware/estimation/delay_predictor.h"
#include "tools/bench/baseline_cholesky48.h"

namespace {

using fw::RobotModel;
constexpr int kNj = RobotModel::kNumJoints;

fw::estimation::EstimatorOutput StandingEstimate() {
  fw::behaviour::HoldPostureConfig hold;
  (void)fw::behaviour::MakeStandingHoldConfig(&hold);
  fw::estimation::EstimatorOutput est;
  est.q = fw::model::NeutralConfiguration<RobotModel>();
  est.q(2) = 0.9;
  for (int j = 0; j < kNj; ++j) est.q(7 + j) = hold.q_nominal_rad[static_cast<std::size_t>(j)];
  for (int i = 0; i < RobotModel::kNv; ++i) est.v(i) = 0.01 * std::sin(i);
  est.contact = fw::estimation::ContactState::kDouble;
  return est;
}

fw::hal::CommandFrame StandingCommand(const fw::estimation::EstimatorOutput& est) {
  fw::hal::CommandFrame f;
  f.motors_enabled = true;
  f.num_joints = kNj;
  for (int j = 0; j < kNj; ++j) {
    auto& c = f.joints[static_cast<std::size_t>(j)];
    c.q_rad = est.q(7 + j);
    c.kd_Nms_per_rad = 20.0;
    c.tau_ff_Nm = 5.0 * std::cos(j);
  }
  return f;
}

void BM_DelayPredict(benchmark::State& state) {
  static fw::estimation::DelayPredictor p;
  static fw::estimation::EstimatorOutput est, out;
  fw::estimation::DelayPredictorConfig c;
  (void)fw::estimation::MakeDefaultDelayPredictorConfig(&c);
  c.delay_ticks = static_cast<int>(state.range(0));
  (void)p.Configure(c);
  est = StandingEstimate();
  const fw::hal::CommandFrame cmd = StandingCommand(est);
  for (int k = 0; k < c.delay_ticks; ++k) p.Record(cmd);
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.Predict(est, &out));
    benchmark::DoNotOptimize(out.q.data());
  }
  state.counters["fallbacks"] = static_cast<double>(p.stats().fallbacks);
}
BENCHMARK(BM_DelayPredict)->Arg(1)->Arg(2)->Arg(4)->Arg(8);

BENCHMARK(BM_BaselineCholesky48);

}  // namespace
BENCHMARK_MAIN();
