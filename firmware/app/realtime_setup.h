// realtime_setup.h: the real-time set-up of the robot process (memory locking, stack prefault,
// SCHED_FIFO, CPU affinity, timer slack), each step reporting success or why it was not possible.
#pragma once

#include <array>
#include <cstddef>

#include "firmware/app/robot_config.h"

namespace fw::app {

struct RtStepResult {
  const char* step = "";      // "mlockall", "prefault_stack", "sched_fifo", "cpu_affinity", ...
  bool attempted = false;     // false: not asked for in the configuration
  bool ok = false;
  int err = 0;                // errno when it failed
  std::array<char, 96> detail{};  // what was done or why not ("EPERM: needs CAP_SYS_NICE ...")
};

struct RtReport {
  static constexpr std::size_t kMaxSteps = 6;
  std::size_t count = 0;
  std::array<RtStepResult, kMaxSteps> steps{};
  bool all_ok() const;
};

// Runs the steps in order: mlockall(MCL_CURRENT | MCL_FUTURE) (first, so later pages are locked
// as they fault in), prefault the stack (touch config.prefault_stack_kib KiB below the caller),
// timer slack 1 ns (PR_SET_TIMERSLACK, so absolute-time sleeps are not rounded up by 50 us),
// SCHED_FIFO at config.priority, pin to config.cpu. A failing step does not stop the others:
// the loop runs anyway and the report says what it runs without. Call it once from the thread
// that will run the loop, before the loop.
RtReport ApplyRealtimeSetup(const RtConfig& config);

// Writes one line per step ("rt: sched_fifo: not possible: ...") to stderr.
void PrintRtReport(const RtReport& report);

}  // namespace fw::app
