// ik_cases.h: the QP inverse kinematics' ticks for the instruction-count harness (fw-timing
// --ik): the manipulation controller is not in the recordings (the tick file has no
// manipulation commands), so the IK is timed open loop, each Step one "tick" of the
// pseudo-recording "ik" (probe mark kInverseKinematics, counter kIkQpIterations).
#pragma once

#include "tools/timing/planner_cases.h"

namespace fw::timing {

// The cases, in order (deterministic): from the standing posture, kIkCaseTicks steps each of
//   reach  both palms to targets 0.35 m ahead and 0.3 m up (hand rows, no constraint active)
//   chest  the right palm commanded into the chest (self-collision rows active)
//   far    the right palm to a target 1.4 m away (joint bounds active, the arm stretched)
// the scenarios of tools/bench/ik_bench.cc.
inline constexpr int kIkCaseTicks = 300;

// Marks each step on `probe`; calls: the first `calls` steps of each case (<= 0: all). Returns
// the number of steps whose status was not kOk.
int RunIkCases(const probe::Probe& probe, CaseHooks* hooks, int calls = 0);

}  // namespace fw::timing
