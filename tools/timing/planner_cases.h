// planner_cases.h: the high and middle levels' calls for the instruction-count harness
// (fw-timing --planner): they are not in the standing controller's tick yet, so they are timed
// per call, each call one "tick" of its own pseudo-recording (marks on the given probe: kPlanner or
// kMiddleLevel, counters kDdpIterations or kMiddleQpIterations; no kTick mark).
#pragma once

#include <cstdint>

#include "firmware/probe/tick_probe.h"
#include "hal/status.h"

namespace fw::timing {

// The cases, in order (deterministic inputs, no randomness):
//   ddp       kDdpCases replans of the 3D point-mass DDP (Eq. 2.1, 2.4) for the three-footstep
//             walk of tools/bench/planner_workloads.h (left stance, three 0.3 m steps every 0.6 s,
//             3 s horizon, 300 knots) from initial CoM states pushed by 0..0.5 m/s sideways and
//             0..0.25 m/s forwards.
//   flywheel  kFlywheelCases solves of the flywheel QP (Eq. 5.5-5.8, 120 variables, 120 angle
//             rows) along a sideways push of 0..0.5 m/s, the terminal value V changing every call
//             (the walking case: no hot start of the factorisation).
inline constexpr int kDdpCases = 6;
inline constexpr int kFlywheelCases = 40;

// Called before and after each call (the timing sink's BeginTick / cost collection).
class CaseHooks {
 public:
  virtual void Before(std::uint64_t index) = 0;
  virtual void After(std::uint64_t index, Status status) = 0;

 protected:
  CaseHooks() = default;
  CaseHooks(const CaseHooks&) = default;
  CaseHooks& operator=(const CaseHooks&) = default;
  ~CaseHooks() = default;
};

// ddp_max_iterations: DdpConfig::max_iterations for the replans (<= 0: the default); calls:
// run only the first `calls` cases (<= 0: all). Returns the number of calls whose status was
// neither kOk nor kIterationLimit with a valid plan.
int RunDdpCases(const probe::Probe& probe, CaseHooks* hooks, int ddp_max_iterations = 0, int calls = 0);
// Returns the number of calls whose status was not kOk.
int RunFlywheelCases(const probe::Probe& probe, CaseHooks* hooks, int calls = 0);

}  // namespace fw::timing
