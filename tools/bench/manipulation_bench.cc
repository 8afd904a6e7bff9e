// manipulation_bench.cc: per-tick cost of the manipulation controller (thesis 4.3: estimator ->
// IK -> ID -> joint law) in the closed loop of the simulation, beside BM_BaselineCholesky48 in
// the same run. firmware_cpu is the thread CPU time of the firmware half (the runtime cycle:
// receive, safety, Controller::Step, send), which excludes preemption.
//
// Each iteration is one control tick of a lockstep run of `sim --scenario reach` (the right hand
// to a target in front and up, then holding); only Controller::Step is timed (steady_clock at the
// marks of the controller's probe), the plant and buses run untimed. The start-up hold posture
// and the hand-over (2 s) run before timing. Counters: tick (the whole Controller::Step),
// estimator, behaviour (the manipulation behaviour, IK QP included), ik (the IK QP step alone),
// assembly (the ID cost assembly), id_solve, medians and worst (wall clock; worst values include
// preemption on a shared machine).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "firmware/controller/controller.h"
#include "firmware/probe/tick_probe.h"
#include "sim_host/lockstep_runner.h"
#include "sim_host/sim_options.h"
#include "tools/bench/stage_times.h"
#include "tools/bench/baseline_cholesky48.h"

namespace {

using fw::bench::Series;
using fw::bench::StageTimes;
using fw::bench::ThreadCpuUs;
using Component = fw::probe::Component;

void BM_ManipulationTickReach(benchmark::State& state) {
  fw::sim::SimOptions o;
  o.scenario = "reach";
  o.duration_s = 3600.0;
  o.quiet = true;
  o.manipulation.have_target = true;
  o.manipulation.target_m = fw::Vec3(0.45, -0.25, 1.1);
  fw::sim::LockstepRunner runner;
  std::string error;
  if (!runner.Init(o, &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  while (runner.time_s() < 2.0) runner.Tick();
  StageTimes st;
  runner.controller_probe().set_sink(&st);
  Series tick, est, behaviour, ik, assembly, solve, firmware_cpu;
  for (auto _ : state) {
    st.BeginTick();
    const double cpu0 = ThreadCpuUs();
    runner.FirmwareStep();
    firmware_cpu.v.push_back(ThreadCpuUs() - cpu0);
    runner.PlantStep();
    const double whole = st.us(Component::kTick);
    state.SetIterationTime(whole * 1e-6);
    tick.v.push_back(whole);
    est.v.push_back(st.us(Component::kEstimator));
    if (st.seen(Component::kQpSolve)) {
      behaviour.v.push_back(st.us(Component::kBehaviour));
      ik.v.push_back(st.us(Component::kInverseKinematics));
      assembly.v.push_back(st.us(Component::kCostAssembly));
      solve.v.push_back(st.us(Component::kQpSolve));
    }
  }
  runner.controller_probe().set_sink(nullptr);
  if (runner.controller().mode() != fw::controller::ControllerMode::kBalance) {
    state.SkipWithError("the controller left whole-body control");
  }
  auto put = [&](const char* name, Series& s) {
    state.counters[std::string(name) + "_median_us"] = s.Median();
    state.counters[std::string(name) + "_worst_us"] = s.Worst();
  };
  put("tick", tick);
  put("estimator", est);
  put("behaviour", behaviour);
  put("ik", ik);
  put("assembly", assembly);
  put("id_solve", solve);
  put("firmware_cpu", firmware_cpu);
}

}  // namespace

BENCHMARK(BM_BaselineCholesky48);
// 6,000 ticks: the reach (about 3 s) and 3 s of holding.
BENCHMARK(BM_ManipulationTickReach)->UseManualTime()->Iterations(6000)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
