// desired_trajectory.h: fills a plan's X*, u* knots from a footstep request (thesis 2.2).
#pragma once

#include <cmath>

#include "hal/status.h"
#include "firmware/planner/nominal_plan.h"
#include "firmware/planner/reference_trajectory.h"

namespace fw::planner {

// Validates the request (ValidatePlanRequest), checks request.dt_s == model.dt_s and the knot
// capacity, then sets plan.n_knots, t0_s, dt_s, request and x_des/u_des at knots 0..N from the
// square-wave reference (the model maps CoP and CoM height to its X*, u*). The plan is marked
// invalid until a solve. Returns kOk, kInvalidInput or kCapacityExceeded (plan untouched).
template <class Model, int kCap>
Status BuildDesired(const PlanRequest& request, const Model& model,
                    NominalPlan<Model, kCap>& plan) {
  const Status st = ValidatePlanRequest(request);
  if (st != Status::kOk) return st;
  if (!(std::fabs(request.dt_s - model.dt_s) <= 1e-12)) return Status::kInvalidInput;
  const int n = PlanKnotCount(request);
  if (n > kCap) return Status::kCapacityExceeded;
  plan.valid = false;
  plan.n_knots = n;
  plan.t0_s = request.t0_s;
  plan.dt_s = request.dt_s;
  plan.request = request;
  for (int k = 0; k <= n; ++k) {
    const ReferencePoint ref = ReferenceAt(request, request.t0_s + request.dt_s * k);
    model.Desired(ref.cop_xy_m, ref.com_z_m, plan.x_des[k], plan.u_des[k]);
  }
  return Status::kOk;
}

}  // namespace fw::planner
