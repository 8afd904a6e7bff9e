// replay_loop.h: feeds a tick recording to the robot's controller alone (no plant, no buses)
// and collects its command stream; shared by fw-replay and the timing harness.
#pragma once

#include <cstdint>
#include <string>

#include "firmware/app/robot_controller.h"
#include "firmware/app/robot_runtime.h"
#include "firmware/app/tick_record.h"
#include "firmware/probe/tick_probe.h"

namespace fw::replay {

struct ReplayOptions {
  // Wall-clock pacing between ticks (replay must not depend on it): a fixed pause, plus a
  // pseudo-random extra pause in [0, jitter_us] drawn from jitter_seed. 0: back to back.
  std::uint32_t pace_us = 0;
  std::uint32_t jitter_us = 0;
  std::uint64_t jitter_seed = 1;
  std::uint64_t max_ticks = 0;  // 0: the whole recording
  // Compare each output with the commands stored in the recording (when it has them).
  bool check_recorded = true;
};

struct ReplayStats {
  std::uint64_t ticks = 0;
  std::uint64_t non_ok_steps = 0;
  std::uint64_t recorded_compared = 0;   // ticks compared with the recording's commands
  std::uint64_t recorded_mismatches = 0; // ... that differ in any bit (status included)
  std::uint64_t first_mismatch_tick = 0;
  std::uint64_t digest = 0;              // FNV-1a 64 over every output (status, frame bits)
};

// Called around every Step (inside the kTick probe scope is the Step itself); may be null.
class TickHooks {
 public:
  virtual void BeforeTick(std::uint64_t tick) = 0;
  virtual void AfterTick(std::uint64_t tick, Status status) = 0;

 protected:
  TickHooks() = default;
  TickHooks(const TickHooks&) = default;
  TickHooks& operator=(const TickHooks&) = default;
  ~TickHooks() = default;
};

// Replays `recording_path` through `controller` (already configured; it is Reset first) at
// t_s = t_ns * 1e-9 for each record, writing the outputs to `output_path` (a tick file with
// commands only; empty path: none). false with *error when a file cannot be read or written.
bool Replay(app::Controller* controller, const std::string& recording_path, const std::string& output_path,
            const ReplayOptions& options, TickHooks* hooks, ReplayStats* stats, std::string* error);

// Bitwise equality of two command frames over the joints in use, and of the statuses.
bool SameCommands(Status a_status, const hal::CommandFrame& a, Status b_status, const hal::CommandFrame& b);

}  // namespace fw::replay
