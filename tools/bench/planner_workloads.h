// planner_workloads.h: the planner request shared by the planner benchmark
// (tools/bench/planner_bench.cc) and the instruction-count cases (tools/timing/planner_cases.cc),
// defined once so both time the same problem.
#pragma once

#include "firmware/planner/com_planner.h"

namespace fw::bench {

// Left stance, then three 0.3 m steps every 0.6 s, feet 0.2 m apart, 3 s horizon (300 knots at
// 10 ms).
inline planner::PlanRequest ThreeStepRequest() {
  planner::PlanRequest r;
  r.horizon_s = 3.0;
  for (int i = 0; i < 4; ++i) {
    planner::Footstep f;
    const bool left = i % 2 == 0;
    f.side = left ? planner::FootSide::kLeft : planner::FootSide::kRight;
    f.pos_m = Vec3(0.3 * i, left ? 0.1 : -0.1, 0.0);
    f.touchdown_s = 0.6 * i;
    IgnoreStatus(r.footsteps.PushBack(f), "4 footsteps fit the request's capacity");
  }
  return r;
}

}  // namespace fw::bench
