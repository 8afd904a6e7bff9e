// wbc_bench.cc: per-tick cost of the whole-body controller in the closed loop of the simulation:
// median and worst of the estimator, the model update, the ID cost/constraint assembly, the QP
// solve, the ID tick (model + assembly + solve) and the whole Controller::Step.
//
// Each benchmark iteration is one control tick of a lockstep run; only Controller::Step is timed
// (manual time, steady_clock at the marks of the controller's probe); the plant, the drivers and
// the buses run untimed. Scenarios: stand (quiet double support), push (a 60 N s push at the pelvis
// every 2 s, alternating front/back/left/right: active sets change), one_foot (CoM shift, contact
// blending, 5 s single support). The start-up hold posture (2 s) runs before timing starts.
// Counters: <stage>_median_us, <stage>_worst_us over every timed tick of the run (wall clock:
// on a shared machine the worst values include preemption); firmware_cpu_* is the thread CPU
// time of the whole firmware half (drivers Receive/Send + Controller::Step), which excludes it.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "firmware/controller/controller.h"
#include "firmware/probe/tick_probe.h"
#include "sim_host/lockstep_runner.h"
#include "sim_host/sim_options.h"
#include "tools/bench/stage_times.h"

namespace {

using fw::bench::Series;
using fw::bench::StageTimes;
using fw::bench::ThreadCpuUs;
using Component = fw::probe::Component;

void Run(benchmark::State& state, const char* scenario, bool pushes) {
  fw::sim::SimOptions o;
  o.scenario = scenario;
  o.duration_s = 3600.0;
  o.quiet = true;
  if (pushes) {
    const double f = 600.0;  // N for 0.1 s: 60 N s
    const double dirs[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (int k = 0; k < 200; ++k) {
      fw::sim::PushSpec p;
      p.t_s = 3.0 + 2.0 * k;
      p.dur_s = 0.1;
      p.force_N = fw::Vec3(f * dirs[k % 4][0], f * dirs[k % 4][1], 0.0);
      o.pushes.push_back(p);
    }
  }
  fw::sim::LockstepRunner runner;
  std::string error;
  if (!runner.Init(o, &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  while (runner.time_s() < 2.0) runner.Tick();  // start-up and hand-over, untimed
  StageTimes st;
  runner.controller_probe().set_sink(&st);
  Series est, model, assembly, solve, id_tick, tick, tick_cpu;
  for (auto _ : state) {
    st.BeginTick();
    const double cpu0 = ThreadCpuUs();
    runner.FirmwareStep();
    tick_cpu.Add(ThreadCpuUs() - cpu0);
    runner.PlantStep();
    const double whole = st.us(Component::kTick);
    state.SetIterationTime(whole * 1e-6);
    tick.Add(whole);
    est.Add(st.us(Component::kEstimator));
    if (st.seen(Component::kQpSolve)) {
      model.Add(st.us(Component::kModelTerms));
      assembly.Add(st.us(Component::kCostAssembly));
      solve.Add(st.us(Component::kQpSolve));
      id_tick.Add(st.us(Component::kModelTerms) + st.us(Component::kCostAssembly) + st.us(Component::kQpSolve));
    }
  }
  runner.controller_probe().set_sink(nullptr);
  if (runner.controller().mode() != fw::controller::ControllerMode::kBalance) {
    state.SkipWithError("the controller left whole-body control (fell or fell back)");
  }
  auto put = [&](const char* name, Series& s) {
    state.counters[std::string(name) + "_median_us"] = s.Median();
    state.counters[std::string(name) + "_worst_us"] = s.Worst();
  };
  put("estimator", est);
  put("model", model);
  put("assembly", assembly);
  put("solve", solve);
  put("id_tick", id_tick);
  put("tick", tick);
  put("firmware_cpu", tick_cpu);
  state.counters["qp_failures"] = static_cast<double>(runner.controller().stats().qp_failure_ticks);
}

void BM_WbcTickStand(benchmark::State& state) { Run(state, "stand", false); }
void BM_WbcTickPushes(benchmark::State& state) { Run(state, "stand", true); }
void BM_WbcTickOneFoot(benchmark::State& state) { Run(state, "one_foot", false); }

// 13,000 ticks each (13 s of simulated time after the start-up; one_foot's script is 13.5 s).
BENCHMARK(BM_WbcTickStand)->UseManualTime()->Iterations(13000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WbcTickPushes)->UseManualTime()->Iterations(13000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WbcTickOneFoot)->UseManualTime()->Iterations(13000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
