// ik_bench.cc: per-tick cost of the QP inverse kinematics (thesis 3.6) beside the project's
// baseline workload, in the same run (compare ratios across machines and load).
//
// Each benchmark iteration is one InverseKinematicsQp::Step of a running reach (the IK alone,
// open loop: its own state is its input). Scenarios: hold (standing, targets at the state), reach
// (both hands to targets in front, the self-collision rows of the torso pairs within range), chest
// (the right hand commanded through the chest: collision rows active), far (a target out of reach:
// joint bounds active). Every 3,000 ticks the run restarts (untimed). Counters: the median and
// worst Step, and the median of its parts (assembly, QP solve, integration with the kinematics
// of the new state), wall clock (steady_clock) and thread CPU time.
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/behaviour/standing_posture.h"
#include "firmware/ik/inverse_kinematics.h"
#include "tools/bench/baseline_cholesky48.h"

namespace {

using Clock = std::chrono::steady_clock;
using fw::Vec3;
using fw::ik::IkTargets;

double Us(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); }
double ThreadCpuUs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
}
double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

fw::ik::ConfigVec Standing() {
  fw::behaviour::HoldPostureConfig hold;
  (void)fw::behaviour::MakeStandingHoldConfig(&hold);
  fw::ik::ConfigVec q = fw::model::NeutralConfiguration<fw::RobotModel>();
  for (int j = 0; j < fw::ik::kNumJoints; ++j) q(7 + j) = hold.q_nominal_rad[static_cast<std::size_t>(j)];
  q(2) = 0.9;
  return q;
}

Vec3 FramePos(const fw::RobotDynamics& d, int f) {
  fw::Mat3 r;
  Vec3 p;
  (void)d.FramePlacement(f, &r, &p);
  return p;
}

enum class Scenario { kHold, kReach, kChest, kFar };

void Setup(fw::ik::InverseKinematicsQp* ik, Scenario s, IkTargets* t) {
  (void)ik->Reset(Standing());
  const fw::RobotDynamics& d = ik->dynamics();
  const fw::ik::IkParams& p = ik->params();
  *t = IkTargets{};
  t->com_pos_m = d.CoM();
  Vec3 pos;
  (void)d.FramePlacement(p.pelvis_frame, &t->pelvis_rot, &pos);
  (void)d.FramePlacement(p.torso_frame, &t->torso_rot, &pos);
  t->joint_q_ref_rad = ik->q().tail<fw::ik::kNumJoints>();
  for (int h = 0; h < 2; ++h) (void)d.FramePlacement(p.hand_frames[static_cast<std::size_t>(h)], &t->hand[static_cast<std::size_t>(h)].rot, &pos);
  const Vec3 lh = FramePos(d, p.hand_frames[0]), rh = FramePos(d, p.hand_frames[1]);
  switch (s) {
    case Scenario::kHold: break;
    case Scenario::kReach:
      t->hand[0].active = t->hand[1].active = true;
      t->hand[0].pos_m = lh + Vec3(0.35, -0.1, 0.3);
      t->hand[1].pos_m = rh + Vec3(0.35, 0.1, 0.3);
      break;
    case Scenario::kChest:
      t->hand[1].active = true;
      t->hand[1].track_orientation = false;
      t->hand[1].pos_m = FramePos(d, p.torso_frame) + Vec3(-0.05, 0.1, 0.3);
      break;
    case Scenario::kFar:
      t->hand[1].active = true;
      t->hand[1].track_orientation = false;
      t->hand[1].pos_m = rh + Vec3(1.2, -0.6, 0.3);
      break;
  }
}

void Run(benchmark::State& state, Scenario scenario) {
  static fw::ik::InverseKinematicsQp ik;
  fw::ik::IkParams params;
  if (!fw::Ok(fw::ik::MakeDefaultIkParams(&params)) || !fw::Ok(ik.Configure(params))) {
    state.SkipWithError("IK configuration failed");
    return;
  }
  IkTargets t;
  Setup(&ik, scenario, &t);
  fw::ik::IkContactMeasurement contacts;
  fw::ik::IkOutput out;
  std::vector<double> step, cpu, assembly, solve, advance;
  long ticks = 0, failures = 0;
  for (auto _ : state) {
    if (ticks > 0 && ticks % 3000 == 0) {
      state.PauseTiming();
      Setup(&ik, scenario, &t);
      state.ResumeTiming();
    }
    const double c0 = ThreadCpuUs();
    const Clock::time_point t0 = Clock::now();
    ik.AdaptAnchors(contacts);
    (void)ik.Assemble(t);
    const Clock::time_point t1 = Clock::now();
    if (!fw::Ok(ik.SolveAssembled())) ++failures;
    const Clock::time_point t2 = Clock::now();
    ik.Advance(&out);
    const Clock::time_point t3 = Clock::now();
    cpu.push_back(ThreadCpuUs() - c0);
    state.SetIterationTime(Us(t0, t3) * 1e-6);
    step.push_back(Us(t0, t3));
    assembly.push_back(Us(t0, t1));
    solve.push_back(Us(t1, t2));
    advance.push_back(Us(t2, t3));
    ++ticks;
  }
  state.counters["step_median_us"] = Median(step);
  state.counters["step_worst_us"] = step.empty() ? 0.0 : *std::max_element(step.begin(), step.end());
  state.counters["step_cpu_median_us"] = Median(cpu);
  state.counters["assembly_median_us"] = Median(assembly);
  state.counters["solve_median_us"] = Median(solve);
  state.counters["advance_median_us"] = Median(advance);
  state.counters["qp_failures"] = static_cast<double>(failures);
}

void BM_IkStepHold(benchmark::State& s) { Run(s, Scenario::kHold); }
void BM_IkStepReach(benchmark::State& s) { Run(s, Scenario::kReach); }
void BM_IkStepChest(benchmark::State& s) { Run(s, Scenario::kChest); }
void BM_IkStepFar(benchmark::State& s) { Run(s, Scenario::kFar); }

}  // namespace

BENCHMARK(BM_BaselineCholesky48);
BENCHMARK(BM_IkStepHold)->UseManualTime()->Iterations(6000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IkStepReach)->UseManualTime()->Iterations(6000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IkStepChest)->UseManualTime()->Iterations(6000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IkStepFar)->UseManualTime()->Iterations(6000)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
