// plan_fixtures.h: footstep requests shared by the planner tests (walks, terrain, stepping).
#pragma once

#include "firmware/planner/plan_request.h"

namespace planner_test {

// A three-footstep forward walk: left stance at the origin, then right, left, right steps of
// 0.3 m every `step_s`, on ground heights heights[0..3], settling until horizon_s.
inline fw::planner::PlanRequest ThreeStepWalk(double step_s = 0.6, double horizon_s = 3.0,
                                              const double* heights = nullptr,
                                              double double_support_s = 0.0) {
  fw::planner::PlanRequest r;
  r.t0_s = 0.0;
  r.dt_s = 0.01;
  r.horizon_s = horizon_s;
  r.double_support_s = double_support_s;
  r.com_height_m = 0.88;
  for (int i = 0; i < 4; ++i) {
    fw::planner::Footstep f;
    const bool left = (i % 2) == 0;
    f.side = left ? fw::planner::FootSide::kLeft : fw::planner::FootSide::kRight;
    f.pos_m = fw::Vec3(0.3 * i, left ? 0.1 : -0.1, heights != nullptr ? heights[i] : 0.0);
    f.touchdown_s = step_s * i;
    (void)r.footsteps.PushBack(f);
  }
  return r;
}

}  // namespace planner_test
