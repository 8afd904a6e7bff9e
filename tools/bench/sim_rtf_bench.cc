// sim_rtf_bench.cc: real-time factor of the host simulation's default scenario (flat ground,
// hold posture, 10 s at 1 kHz, no log), single-threaded. The "sim_s_per_s" counter is simulated
// seconds per second of CPU time (= the real-time factor on one core); set-up is not timed.
#include <benchmark/benchmark.h>

#include <string>

#include "sim_host/lockstep_runner.h"
#include "sim_host/sim_options.h"

namespace {

void BM_SimDefaultScenario10s(benchmark::State& state) {
  double simulated_s = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    fw::sim::SimOptions options;  // the sim binary's defaults: flat ground, hold posture
    fw::sim::LockstepRunner runner;
    std::string error;
    if (!runner.Init(options, &error)) {
      state.SkipWithError(error.c_str());
      break;
    }
    state.ResumeTiming();
    while (!runner.finished()) runner.Tick();
    simulated_s += runner.time_s();
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimDefaultScenario10s)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
