// walk_planner.h: the walking behaviour's CoM planner (thesis Ch. 2, DDP on the 3D point mass of
// Eq. 2.1, or the LIPM) behind the deterministic hand-off, and the plan sampled into what the
// whole-body QP needs: CoM position, velocity and acceleration, the planned CoP, and the value
// function (V_x, V_xx of Eq. 2.2) in the 6-D CoM state of Eq. 3.21.
#pragma once

#include <cstdint>

#include "firmware/probe/tick_probe.h"
#include "hal/status.h"
#include "firmware/planner/com_planner.h"
#include "firmware/walking/plan_handoff.h"
#include "firmware/walking/walking_config.h"

namespace fw::walking {

// Knot capacity of a walking plan: 4 s at 10 ms, enough for three 0.8 s steps and 1 s of
// settling (3.4 s); longer requests are shortened by the caller (WalkPlanner::MaxHorizon).
inline constexpr int kWalkPlanKnots = 400;
using WalkPointMassPlanner = planner::ComPlanner<planner::PointMassModel, kWalkPlanKnots>;
using WalkLipmPlanner = planner::ComPlanner<planner::LipmModel, kWalkPlanKnots>;

// The plan at one instant, in the CoM state X = [x; xdot] (world, m, m/s) of Eq. 3.21.
struct ComPlanPoint {
  Vec3 com_m = Vec3::Zero();
  Vec3 com_vel_mps = Vec3::Zero();
  Vec3 com_acc_mps2 = Vec3::Zero();  // the model's acceleration at the nominal state and control
  Vec2 cop_m = Vec2::Zero();         // planned CoP (world xy)
  Vec6 x_nom = Vec6::Zero();         // nominal X (LIPM: z from the reference, z velocity 0)
  Vec6 vx = Vec6::Zero();            // dV/dX at the nominal (zero rows for LIPM's z)
  Mat6 vxx = Mat6::Zero();           // d2V/dX2
};

// The ID QP's value-function term from a plan point (Eq. 3.22-3.23): V_xx = V'^T V' (Cholesky,
// upper factor) and the set point X* = x_nom - V_xx^-1 V_x, the minimum of the local model of
// Eq. 2.2. planar: only rows (x, y, xd, yd) (the LIPM has no z); the other rows of V' are zero.
// false (outputs untouched) when V_xx is not positive definite on those rows.
bool ValueFunctionTerm(const ComPlanPoint& p, bool planar, Mat6* value_sqrt, Vec6* setpoint);

class WalkPlanner {
 public:
  // kOk; kInvalidInput (bad hand-off or DDP settings, non-positive mass, gravity or height).
  Status Configure(PlannerModel model, const HandoffConfig& handoff, const planner::DdpConfig& ddp, double mass_kg,
                   double gravity_mps2, double lipm_height_m);
  void Reset();
  PlannerModel model() const { return model_; }
  // Knot spacing of every request, s.
  static constexpr double kKnot_s = 0.01;
  // Longest horizon a request may have, s.
  static constexpr double MaxHorizon() { return kKnot_s * kWalkPlanKnots; }

  // Requests a plan at tick k from the CoM state x0 = [pos; vel] (world). Hand-off statuses.
  // The plan is made in a frame whose z = 0 is ground_z_m (the current stance sole): Eq. 2.1's
  // xdd = (x - px) Fz / (m z) needs z above the CoP, not above the estimator's origin, which
  // drifts in height by millimetres per step (touchdown anchors). Samples come back in world z.
  Status Request(const probe::Probe& probe, std::uint64_t tick, const planner::PlanRequest& request, const Vec6& x0, double ground_z_m);
  // Deferred hand-off (HandoffConfig::synchronous false): a request waits for RunPending.
  bool WorkPending() const;
  // Solves the pending request inside a probe::Component::kPlanner mark (DDP iterations counted).
  void RunPending(const probe::Probe& probe);
  // Once per tick; true when a new plan became active in this tick.
  bool Update(std::uint64_t tick);
  bool has_plan() const;
  bool in_flight() const;
  // The plan at t_s (clamped to it). kNotReady without a plan.
  Status Sample(double t_s, ComPlanPoint* out) const;
  // The plan's linear policy (Eq. 2.3) at t_s for the CoM state x = [pos; vel] (world), and the
  // CoM acceleration the model gives under it (thesis 3.5.2: Pdot* from the DDP policy through
  // the point-mass model): *cop the policy's CoP (world xy), *acc the acceleration. kNotReady
  // without a plan, kInvalidInput for a non-finite state or a point-mass state below 0.2 m.
  Status Policy(double t_s, const Vec6& x, Vec3* acc, Vec2* cop) const;
  // The request of the active plan (nullptr without one), in the plan's ground frame.
  const planner::PlanRequest* active_request() const;
  double ground_z() const { return ground_z_; }
  const HandoffStats& stats() const;
  // The point-mass planner's workspace and the LIPM planner's (benchmarks, tests).
  PlanHandoff<WalkPointMassPlanner>& point_mass() { return point_mass_; }
  PlanHandoff<WalkLipmPlanner>& lipm() { return lipm_; }
  const PlanHandoff<WalkPointMassPlanner>& point_mass() const { return point_mass_; }
  const PlanHandoff<WalkLipmPlanner>& lipm() const { return lipm_; }

 private:
  PlannerModel model_ = PlannerModel::kPointMass;
  PlanHandoff<WalkPointMassPlanner> point_mass_;
  PlanHandoff<WalkLipmPlanner> lipm_;
  std::uint64_t published_ = 0;
  bool synchronous_ = true;        // solve inside Request (the hand-offs themselves defer)
  planner::PlanRequest shifted_;   // the request in the ground frame
  double pending_ground_z_ = 0.0;  // ground height of the plan in flight
  double ground_z_ = 0.0;          // ground height of the active plan
};

}  // namespace fw::walking
