// plan_request.h: what the CoM planner is asked for: start time, horizon, knots, footsteps.
#pragma once

#include "firmware/planner/footstep.h"
#include "firmware/robot/robot_constants.h"

namespace fw::planner {

// Knot capacity of every plan: 512 knots = 5.12 s at dt = 10 ms. A three-footstep plan at the
// DRC cadence (0.8 s steps plus ~1 s settling, thesis 4.2) needs about 340 knots.
inline constexpr int kMaxPlanKnots = 512;

struct PlanRequest {
  double t0_s = 0.0;              // time of knot 0, where the initial state is given [s]
  double dt_s = 0.01;             // knot spacing [s]; must equal the model's dt_s
  double horizon_s = 3.0;         // plan length [s]; n_knots = round(horizon_s / dt_s)
  double double_support_s = 0.0;  // CoP transfer duration after each touchdown [s] (0: square wave)
  double com_height_m = robot::kNominalComHeight_m;  // desired CoM height above the stance foot [m] (thesis 5.2.2)
  FootstepSequence footsteps;     // ordered by touchdown_s; footsteps[0] is the current stance
};

}  // namespace fw::planner
