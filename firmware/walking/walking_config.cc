// walking_config.cc: walking defaults and their validation.
#include "firmware/walking/walking_config.h"

#include <cmath>

#include "firmware/behaviour/hold_posture.h"
#include "firmware/behaviour/standing_posture.h"

namespace fw::walking {

const char* PlannerModelName(PlannerModel m) {
  switch (m) {
    case PlannerModel::kPointMass: return "point_mass";
    case PlannerModel::kLipm: return "lipm";
  }
  return "unknown";
}

Status MakeDefaultWalkingConfig(WalkingConfig* config) {
  WalkingConfig c;
  const Status s = behaviour::MakeStandingPostureTask(&c.joint_posture_rad, &c.posture_joint);
  if (!Ok(s)) return s;
  *config = c;
  return Status::kOk;
}

void ApplyWalkingIdWeights(wbc::IdParams* params) {
  params->weights.com = 3.0;
  params->weights.angular_momentum = 0.003;
}

Status ValidateWalkingConfig(const WalkingConfig& c) {
  if (!Ok(ValidateWalkLimits(c.limits)) || !Ok(ValidateGaitConfig(c.gait)) || !Ok(ValidateSwingShape(c.swing)) ||
      !Ok(ValidateSwingShape(c.swing_stairs)) || !Ok(ValidateMiddleLevelConfig(c.middle)) || !std::isfinite(c.step_height_threshold_m) ||
      c.step_height_threshold_m < 0.0 ||
      c.handoff.latency_ticks < 1 || c.ddp.max_iterations < 1 || c.ddp.max_iterations > planner::kMaxDdpIterations) {
    return Status::kInvalidInput;
  }
  if (c.planner_model != PlannerModel::kPointMass && c.planner_model != PlannerModel::kLipm) {
    return Status::kInvalidInput;
  }
  const double positive[] = {c.default_step_time_s, c.first_transfer_s, c.plan_settle_s, c.stand_blend_s,
                             c.resume_stable_s,     c.pause_force_N,    c.pause_com_error_m};
  for (double x : positive) {
    if (!std::isfinite(x) || !(x > 0.0)) return Status::kInvalidInput;
  }
  const double non_negative[] = {c.double_support_s, c.stance_width_m, c.touchdown_depth_m, c.com_height_drop_m, c.offset_ramp_s,
                                 c.late_speed_mps,   c.late_acc_mps2,  c.settle_after_s, c.switch_blend_s,
                                 c.placement_gain,   c.placement_max_m};
  for (double x : non_negative) {
    if (!std::isfinite(x) || x < 0.0) return Status::kInvalidInput;
  }
  if (!std::isfinite(c.replan_fraction) || !(c.replan_fraction > 0.0) || !(c.replan_fraction < 1.0) ||
      c.plan_steps < 1 || c.plan_steps > 8 || !c.joint_posture_rad.allFinite()) {
    return Status::kInvalidInput;
  }
  if (c.default_step_time_s < c.limits.min_step_time_s || c.default_step_time_s > c.limits.max_step_time_s) {
    return Status::kInvalidInput;
  }
  return Status::kOk;
}

}  // namespace fw::walking
