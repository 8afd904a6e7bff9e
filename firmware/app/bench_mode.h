// bench_mode.h: fw-robot's benchmark mode: the robot's controller replays a tick recording
// (sensor frames from the simulation or the robot, no buses) under the real-time set-up and
// reports per-component wall time per tick (p50 / p99 / max) from the tick probe marks.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>

#include "firmware/controller/controller.h"
#include "hal/status.h"
#include "firmware/probe/tick_probe.h"

namespace fw::app {

// Most ticks one benchmark run keeps (recording length x repeats is cut there).
inline constexpr std::size_t kMaxBenchTicks = 20000;

struct BenchOptions {
  const char* recording = nullptr;  // tick file with sensors (firmware/app/tick_record.h)
  std::uint32_t repeat = 1;         // passes over the recording (the controller is Reset between)
  std::uint32_t warmup_ticks = 100; // first ticks of the first pass not counted (caches, faults)
};

// Per-component wall-time statistics of a run, ns.
struct BenchComponentStats {
  bool present = false;           // the component was marked in at least one counted tick
  std::uint64_t ticks = 0;        // counted ticks in which it was marked
  std::uint64_t p50_ns = 0, p99_ns = 0, max_ns = 0;
  std::uint64_t max_tick = 0;     // tick index (in the recording) of the maximum
};

struct BenchResult {
  Status status = Status::kNotReady;  // kOk; the reader's status when the recording is bad
  std::uint64_t ticks = 0;            // counted ticks
  std::uint64_t non_ok_steps = 0;     // counted ticks whose Step status was not kOk
  std::array<BenchComponentStats, probe::kNumComponents> components{};
  std::array<int, probe::kNumCounters> counter_max{};  // worst iteration counts seen
};

// Runs the benchmark with `controller` (configured by the caller) through the replay loop
// (firmware/app/replay_loop.h). Wall time comes from CLOCK_MONOTONIC at every mark of the
// controller's probe (its sink is set for the run and restored after). The storage for the
// samples is static (kMaxBenchTicks x components x 4 bytes, 720 KB). Not reentrant.
BenchResult RunBench(controller::Controller* controller, const BenchOptions& options);

// One line per component: "bench: <name> p50_us= p99_us= max_us= max_tick= ticks=", then the
// worst iteration counts.
void PrintBenchResult(std::FILE* out, const BenchResult& result);

}  // namespace fw::app
