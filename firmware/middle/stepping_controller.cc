// stepping_controller.cc: CoP policy clamp, value samples, timing/placement search per tick.
#include "firmware/middle/stepping_controller.h"

#include <algorithm>
#include <cmath>

namespace fw::middle {

void SteppingController::BeginSwing(double now_s, double time_to_touchdown_s) {
  touchdown_prev_s_ = now_s + time_to_touchdown_s;
  swing_started_ = std::isfinite(touchdown_prev_s_);
}

Status SteppingController::Update(const SteppingInput& in, SteppingCommand& out) {
  // Safe command first.
  out = SteppingCommand{};
  const planner::Footstep& st = in.stance;
  const bool stance_ok = st.pos_m.allFinite() && std::isfinite(st.yaw_rad);
  const Vec2 foot = stance_ok ? Vec2(st.pos_m.head<2>()) : Vec2::Zero();
  out.cop_xy_m = foot;
  out.foot_xy_m = stance_ok && in.planned_next_xy_m.allFinite()
                      ? ProjectIntoRegion(config.region, foot, st.yaw_rad, st.side,
                                          in.planned_next_xy_m)
                      : foot;
  const double nominal_ttd =
      std::isfinite(in.planned_touchdown_s - in.now_s)
          ? std::max(in.planned_touchdown_s - in.now_s, 0.0) : 0.0;
  out.time_to_touchdown_s = nominal_ttd;
  out.touchdown_s = in.now_s + nominal_ttd;
  if (in.plan == nullptr || !in.plan->valid || !swing_started_) return Status::kNotReady;
  if (!stance_ok || !in.com.allFinite() || !std::isfinite(in.now_s) ||
      !in.planned_next_xy_m.allFinite() || !std::isfinite(in.planned_touchdown_s) ||
      !std::isfinite(in.next_stance_s) || !(in.next_stance_s > 0.0)) {
    return Status::kInvalidInput;
  }
  // Stance CoP: the DDP policy (Eq. 2.3) of the current stance, bounded by the stance foot. A
  // swing that outlasts its planned touchdown keeps the policy of the stance's last instant
  // (the plan's later knots belong to the next foot).
  const double policy_s = std::min(in.now_s, in.planned_touchdown_s - 1e-6);
  planner::LipmModel::Control u;
  Status s = in.plan->Policy(policy_s, in.com, u);
  if (s != Status::kOk) return s;
  out.cop_xy_m = ClampToFoot(u, foot, st.yaw_rad, config.foot_half_size_m);
  out.cop_saturated = (out.cop_xy_m - u).norm() > 1e-12;

  // Value samples along the nominal next stance, phase-aligned to the planned touchdown.
  s = SampleLipmPlan(*in.plan, in.planned_touchdown_s + config.double_support_s,
                     in.next_stance_s, samples_);
  if (s != Status::kOk) return s;
  FootPlacementInput& p = timing_in_.placement;
  p.com = in.com;
  p.stance_xy_m = foot;
  p.stance_yaw_rad = st.yaw_rad;
  p.stance_side = st.side;
  p.time_to_touchdown_s = nominal_ttd;
  p.double_support_s = config.double_support_s;
  p.planned_xy_m = in.planned_next_xy_m;
  p.placement_weight = config.placement_weight;
  p.omega_radps = config.omega_radps;
  p.region = config.region;
  p.samples = &samples_;
  timing_in_.optimise_timing = config.strategy != SteppingStrategy::kPlacementOnly;
  timing_in_.optimise_placement = config.strategy != SteppingStrategy::kTimingOnly;
  timing_in_.bounds = StepTimingBounds(touchdown_prev_s_ - in.now_s, config.timing_window_s,
                                       config.timing_cap_s);
  s = timing_.Solve(timing_in_, timing_out_);
  out.placement = timing_out_.placement;
  if (s != Status::kOk) return s;
  out.foot_xy_m = timing_out_.placement.foot_xy_m;
  out.time_to_touchdown_s = timing_out_.time_to_touchdown_s;
  out.touchdown_s = in.now_s + out.time_to_touchdown_s;
  touchdown_prev_s_ = out.touchdown_s;
  return Status::kOk;
}

}  // namespace fw::middle
