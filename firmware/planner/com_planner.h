// com_planner.h: the high-level entry point: footstep request + initial CoM state -> NominalPlan.
#pragma once

#include "firmware/planner/ddp_planner.h"
#include "firmware/planner/desired_trajectory.h"

namespace fw::planner {

// Holds the model, the Eq. 2.4 cost, the DDP settings and the DDP workspace. Plan() builds
// X*, u* from the request and runs DDP from x0 into `out`. Statuses: those of BuildDesired and
// DdpPlanner::Solve; `out` is valid exactly when kOk or kIterationLimit is returned.
//   PointMassPlanner  3D point mass (Eq. 2.1), Eq. 2.5 weights: rough terrain, the DRC walker.
//   LipmPlanner       constant-height LIPM: one iteration, equal to the LQR/Riccati solution.
//   FlywheelPlanner   one plane of the LIPFM (Eq. 5.5): terminal values for the flywheel QP.
template <class Model, int kCap = kMaxPlanKnots>
class ComPlanner {
 public:
  using Plan = NominalPlan<Model, kCap>;
  Model model{};
  QuadraticCost<Model> cost{};
  DdpConfig config{};

  Status MakePlan(const PlanRequest& request, const typename Model::State& x0, Plan& out,
               DdpReport* report = nullptr) {
    const Status st = BuildDesired(request, model, out);
    if (st != Status::kOk) {
      out.valid = false;
      if (report != nullptr) report->status = st;
      return st;
    }
    return ddp_.Solve(model, cost, config, x0, out, report);
  }

  const DdpPlanner<Model, kCap>& ddp() const { return ddp_; }

 private:
  DdpPlanner<Model, kCap> ddp_;
};

using PointMassPlanner = ComPlanner<PointMassModel>;
using LipmPlanner = ComPlanner<LipmModel>;
using FlywheelPlanner = ComPlanner<LipFlywheelModel>;

}  // namespace fw::planner
