// reference_trajectory.cc: square-wave CoP reference with optional smooth double-support transfer.
#include "firmware/planner/reference_trajectory.h"

#include <cmath>

namespace fw::planner {

int PlanKnotCount(const PlanRequest& request) {
  if (!(request.dt_s > 0.0) || !std::isfinite(request.horizon_s / request.dt_s)) return 0;
  const double n = std::round(request.horizon_s / request.dt_s);
  if (n < 0.0 || n > 1e6) return 0;
  return static_cast<int>(n);
}

Status ValidatePlanRequest(const PlanRequest& request) {
  if (!std::isfinite(request.t0_s) || !std::isfinite(request.dt_s) || !(request.dt_s > 0.0) ||
      !std::isfinite(request.horizon_s) || !std::isfinite(request.double_support_s) ||
      request.double_support_s < 0.0 || !std::isfinite(request.com_height_m) ||
      !(request.com_height_m > 0.0) || request.footsteps.empty()) {
    return Status::kInvalidInput;
  }
  const int n = PlanKnotCount(request);
  if (n < 1) return Status::kInvalidInput;
  if (n > kMaxPlanKnots) return Status::kCapacityExceeded;
  for (std::size_t i = 0; i < request.footsteps.size(); ++i) {
    const Footstep& f = request.footsteps[i];
    if (!f.pos_m.allFinite() || !std::isfinite(f.yaw_rad) || !std::isfinite(f.touchdown_s)) {
      return Status::kInvalidInput;
    }
    if (i > 0) {
      const double stance_s = f.touchdown_s - request.footsteps[i - 1].touchdown_s;
      if (stance_s < 0.0) return Status::kInvalidInput;
      if (i > 1 && stance_s < request.double_support_s) return Status::kInvalidInput;
    }
  }
  return Status::kOk;
}

ReferencePoint ReferenceAt(const PlanRequest& request, double t_s) {
  ReferencePoint ref;
  const FootstepSequence& steps = request.footsteps;
  if (steps.empty()) return ref;
  // A touchdown within kTimeEpsilon of t counts as done, so knot times computed as t0 + k dt
  // from different t0 agree on which foot is the stance foot.
  constexpr double kTimeEpsilon_s = 1e-9;
  int i = 0;
  for (std::size_t k = 1; k < steps.size(); ++k) {
    if (steps[k].touchdown_s <= t_s + kTimeEpsilon_s) i = static_cast<int>(k);
  }
  const Footstep& cur = steps[static_cast<std::size_t>(i)];
  Vec2 cop = cur.pos_m.head<2>();
  double ground = cur.pos_m.z();
  const double since_td = t_s - cur.touchdown_s;
  if (i > 0 && request.double_support_s > 0.0 && since_td < request.double_support_s) {
    const Footstep& prev = steps[static_cast<std::size_t>(i - 1)];
    const double s = since_td / request.double_support_s;
    const double blend = s * s * (3.0 - 2.0 * s);
    cop = prev.pos_m.head<2>() + blend * (cop - prev.pos_m.head<2>());
    ground = prev.pos_m.z() + blend * (ground - prev.pos_m.z());
  }
  ref.cop_xy_m = cop;
  ref.com_z_m = ground + request.com_height_m;
  ref.stance_index = i;
  return ref;
}

}  // namespace fw::planner
