// run_verdict.h: the honest outcome of a simulation run from the plant's ground truth, and the
// exit status it gives `sim` (0 the scenario's outcome was reached, 1 it was not).
#pragma once

#include <string>

#include "sim_host/lockstep_runner.h"
#include "sim_host/sim_options.h"

namespace fw::sim {

enum class Outcome { kStanding, kFloating, kFell, kLeftTheGround, kDrifted };

struct Verdict {
  Outcome outcome = Outcome::kStanding;
  std::string text;    // "standing", "FELL (pelvis 0.17 m, 0.19 of its start)", ...
  int exit_status = 0; // 0 for kStanding and kFloating (terrain space), else 1
};

// Standing means: the pelvis never below half its start height and at the end within 20 % of
// it, never more than 0.25 m above its start (a robot thrown up is not standing), upright at
// the end (pelvis tilt below 0.5 rad), and its ground position within 0.5 m of the start.
// Terrain space has no ground: floating.
Verdict JudgeRun(const SimOptions& options, const RunStats& stats);

}  // namespace fw::sim
