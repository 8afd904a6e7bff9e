// reference_trajectory.h: the desired CoP / CoM-height reference built from a footstep sequence.
#pragma once

#include "hal/status.h"
#include "firmware/planner/plan_request.h"

namespace fw::planner {

// Reference at one instant: the desired CoP (world xy) and the desired CoM height.
struct ReferencePoint {
  Vec2 cop_xy_m = Vec2::Zero();
  double com_z_m = 0.0;      // ground height of the stance foot + request.com_height_m
  int stance_index = 0;      // index of the stance footstep at that time
};

// Checks a request: finite fields, dt > 0, 1 <= knots <= kMaxPlanKnots, footsteps non-empty and
// ordered by touchdown time, double support not longer than any stance. Returns kOk,
// kInvalidInput or kCapacityExceeded (too many knots).
Status ValidatePlanRequest(const PlanRequest& request);
// Number of control intervals of the plan, round(horizon_s / dt_s).
int PlanKnotCount(const PlanRequest& request);
// Square-wave reference at time t_s (thesis 2.2): the CoP at the stance foot, the CoM height
// above it; during the first double_support_s after a touchdown both blend from the previous
// foot with a smoothstep 3s^2 - 2s^3. Before footsteps[0] the first foot is used.
ReferencePoint ReferenceAt(const PlanRequest& request, double t_s);

}  // namespace fw::planner
