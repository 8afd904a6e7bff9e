// walk_scenario.cc: options, footstep file, command and figures of `sim --scenario walk`.
#include "sim_host/walk_scenario.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace fw::sim {
bool WalkScenario::Init(const WalkOptions& options, std::string* error) {
  options_ = options;
  footsteps_.Clear();
  if (!options.footsteps_path.empty() && !LoadFootstepFile(options.footsteps_path, &footsteps_, error)) return false;
  return true;
}

bool WalkScenario::Configure(controller::ControllerConfig* c, std::string* error) const {
  c->walking_enabled = true;
  // The planner as the slower task: requested in the tick, solved after it (LockstepRunner).
  c->walking.handoff.synchronous = false;
  c->walking.planner_model =
      options_.planner == "lipm" ? walking::PlannerModel::kLipm : walking::PlannerModel::kPointMass;
  walking::ApplyWalkingIdWeights(&c->id);
  c->joint.alpha = walking::kWalkingVelocityAlpha;
  if (options_.value_weight >= 0.0) c->id.weights.value_function = options_.value_weight;
  if (const char* e = std::getenv("WALK_FOOT_W")) {
    c->id.weights.foot = std::atof(e);
    c->id.weights.stance_foot_factor = 100.0 / c->id.weights.foot;
  }
  if (const char* e = std::getenv("WALK_QDD_W")) c->id.weights.qdd = std::atof(e);
  if (const char* e = std::getenv("WALK_CLEAR")) c->walking.swing.clearance_m = std::atof(e);
  if (const char* e = std::getenv("WALK_DROP")) c->walking.com_height_drop_m = std::atof(e);
  if (const char* e = std::getenv("WALK_XY0")) c->walking.swing.xy_start_fraction = std::atof(e);
  if (const char* e = std::getenv("WALK_DS")) c->walking.double_support_s = std::atof(e);
  if (const char* e = std::getenv("WALK_W_ANG")) c->id.weights.angular_momentum = std::atof(e);
  if (const char* e = std::getenv("WALK_W_COM")) c->id.weights.com = std::atof(e);
  if (const char* e = std::getenv("WALK_KP_SW")) c->id.gains.swing_kp_lin *= std::atof(e);
  if (const char* e = std::getenv("WALK_W_PELVIS")) c->id.weights.pelvis = std::atof(e);
  if (const char* e = std::getenv("WALK_W_TORSO")) c->id.weights.torso = std::atof(e);
  if (const char* e = std::getenv("WALK_COM_KP")) c->id.gains.com_kp.head<2>() *= std::atof(e);
  if (const char* e = std::getenv("WALK_COM_KD")) c->id.gains.com_kd.head<2>() *= std::atof(e);
  if (const char* e = std::getenv("WALK_PAUSE_E")) c->walking.pause_com_error_m = std::atof(e);
  if (const char* e = std::getenv("WALK_KQD")) {
    for (std::size_t j = 0; j < c->joint.gains.size(); ++j) {
      if (c->joint.integrate_velocity[j]) c->joint.gains[j].kqd_Nms_per_rad *= std::atof(e);
    }
  }
  if (const char* e = std::getenv("WALK_ALPHA")) c->joint.alpha = std::atof(e);
  if (const char* e = std::getenv("WALK_PLACE")) c->walking.placement_gain = std::atof(e);
  if (std::getenv("WALK_FROM_EST")) c->walking.replan_from_estimate = true;
  if (std::getenv("WALK_POLICY")) c->walking.com_feedback = walking::ComFeedback::kPolicy;
  if (const char* e = std::getenv("WALK_XY1")) c->walking.swing.xy_end_fraction = std::atof(e);
  if (!Ok(walking::ValidateWalkingConfig(c->walking))) {
    *error = "the walking configuration is invalid";
    return false;
  }
  return true;
}

void WalkScenario::BeforeTick(controller::Controller* c, double t_s) {
  if (sent_ || c->mode() != controller::ControllerMode::kBalance || t_s < options_.command_t_s) return;
  walking::MotionCommand cmd;
  if (!footsteps_.empty()) {
    cmd.kind = walking::MotionKind::kWalkFootsteps;
    cmd.footsteps = footsteps_;
  } else {
    cmd.kind = walking::MotionKind::kWalkVelocity;
    cmd.velocity = walking::VelocityCommand{options_.speed_mps, options_.lateral_mps, options_.turn_radps,
                                            options_.step_time_s};
    cmd.distance_m = options_.distance_m;
  }
  walking::CommandCheck check;
  const Status s = c->SetMotionCommand(cmd, &check);
  if (s == Status::kNotReady) return;  // the behaviour has not started yet: next tick
  sent_ = true;
  char* buf = pending_message_;
  const std::size_t size = sizeof pending_message_;
  if (Ok(s)) {
    char sat[160];
    walking::FormatSaturation(check.saturated, sat, sizeof sat);
    std::snprintf(buf, size, "%s command accepted at t = %.3f s; saturated to the limits: %s (%d values)",
                  walking::MotionKindName(cmd.kind), t_s, sat, check.saturated_values);
  } else {
    char where[48] = "";
    if (check.error_index >= 0) std::snprintf(where, sizeof where, " at footstep %d", check.error_index + 1);
    std::snprintf(buf, size, "%s command REJECTED at t = %.3f s (%s): %s%s; the robot keeps standing",
                  walking::MotionKindName(cmd.kind), t_s, StatusName(s), walking::CommandErrorName(check.error), where);
  }
  message_pending_ = true;
}

void WalkScenario::AfterTick(const controller::Controller& c, const OdeWorld& world, int pelvis_link,
                             const int sole_link[2], double t_s) {
  if (message_pending_) {
    message_pending_ = false;
    figures_.command_message = pending_message_;
    std::printf("sim: %s\n", pending_message_);
    std::fflush(stdout);
  }
  const Vec3 pelvis = world.LinkPose(pelvis_link).translation();
  const Vec2 pelvis_ctl = pelvis.head<2>() - frame_offset_;
  if (pelvis.z() < 0.6) figures_.fell = true;
  const walking::WalkingBehaviour& w = c.walking();
  if (sent_ && !have_start_) {
    pelvis_start_ = pelvis_ctl;
    have_start_ = true;
  }
  if (have_start_) figures_.distance_m = (pelvis_ctl - pelvis_start_).norm();
  const walking::GaitCounters& gc = w.gait().counters();
  if (figures_.walk_start_t_s < 0.0 && w.gait().actual_liftoff_s() >= 0.0) figures_.walk_start_t_s = w.gait().actual_liftoff_s();
  if (gc.steps != steps_seen_) {
    steps_seen_ = gc.steps;
    figures_.walk_end_t_s = t_s;
    const int side = walking::SideIndex(w.last_step_side());
    const Vec2 sole = world.LinkPose(sole_link[side]).translation().head<2>() - frame_offset_;
    figures_.max_placement_error_m =
        std::fmax(figures_.max_placement_error_m, (sole - w.step_target().pos_m.head<2>()).norm());
  }
  figures_.steps = gc.steps;
  figures_.pauses = gc.pauses;
  figures_.early = gc.early_touchdowns;
  figures_.late = gc.late_touchdowns;
  figures_.missed = gc.missed_touchdowns;
  figures_.commands_rejected = w.stats().commands_rejected;
  figures_.saturated_values = w.stats().saturated_values;
  figures_.qp_failures = c.stats().qp_failure_ticks;
  if (w.mode() == walking::WalkMode::kWalking) {
    const double e = (c.dynamics().CoM() - c.targets().com_pos_m).norm();
    com_err_sq_sum_ += e * e;
    ++com_err_n_;
    figures_.com_tracking_max_m = std::fmax(figures_.com_tracking_max_m, e);
    figures_.com_tracking_rms_m = std::sqrt(com_err_sq_sum_ / static_cast<double>(com_err_n_));
  }
  figures_.estimator_drift_m = (c.estimate().base_pos_world_m.head<2>() - pelvis_ctl).norm();
  if (figures_.walk_end_t_s > figures_.walk_start_t_s && figures_.walk_start_t_s >= 0.0 && have_start_) {
    // Forward: along the heading of the feet at the start.
    const double yaw0 = 0.5 * (w.foot(0).yaw_rad + w.foot(1).yaw_rad);
    (void)yaw0;
    figures_.average_speed_mps = figures_.distance_m / (figures_.walk_end_t_s - figures_.walk_start_t_s);
  }
}

std::vector<std::string> WalkScenario::LogColumns() {
  return {"walk_mode",  "walk_phase", "walk_steps", "com_plan_x", "com_plan_y", "com_plan_z", "cop_plan_x",
          "cop_plan_y", "step_x",     "step_y",     "step_yaw",   "l_foot_ref_x", "l_foot_ref_y", "l_foot_ref_z",
          "r_foot_ref_x", "r_foot_ref_y", "r_foot_ref_z", "plan_off_x", "plan_off_y", "plan_alpha", "plans",
          "plan_misses"};
}

void WalkScenario::PutLogValues(const controller::Controller& c, std::vector<double>* row, std::size_t* k) {
  const walking::WalkingBehaviour& w = c.walking();
  const double v[] = {static_cast<double>(static_cast<int>(w.mode())),
                      static_cast<double>(static_cast<int>(w.phase())),
                      static_cast<double>(w.gait().counters().steps),
                      w.com_target().x(),
                      w.com_target().y(),
                      w.com_target().z(),
                      w.cop_target().x(),
                      w.cop_target().y(),
                      w.step_target().pos_m.x(),
                      w.step_target().pos_m.y(),
                      w.step_target().yaw_rad,
                      w.foot_target(0).pos_m.x(),
                      w.foot_target(0).pos_m.y(),
                      w.foot_target(0).pos_m.z(),
                      w.foot_target(1).pos_m.x(),
                      w.foot_target(1).pos_m.y(),
                      w.foot_target(1).pos_m.z(),
                      w.plan_offset().x(),
                      w.plan_offset().y(),
                      w.offset_alpha(),
                      static_cast<double>(w.planner().stats().published),
                      static_cast<double>(w.planner().stats().missed)};
  for (double x : v) (*row)[(*k)++] = x;
}

}  // namespace fw::sim
