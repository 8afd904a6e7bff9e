// walk_scenario.cc: options, footstep file, command and figures of `sim --scenario walk`.
#include "sim_host/walk_scenario.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace fw::sim {
bool WalkScenario::Init(const WalkOptions& options, std::string* error) {
  options_ = options;
  footsteps_.Clear();
  if (!options.footsteps_path.empty() && !LoadFootstepFile(options.footsteps_path, &footsteps_, error)) return false;
  return true;
}

bool WalkScenario::Configure(controller::ControllerConfig* c, std::string* error) const {
  // MakeControllerConfig (controller_variant.cc) made the walking configuration of variant
  // walk=V; the walking options add the planner, the value-function weight and the command.
  c->walking.planner_model =
      options_.planner == "lipm" ? walking::PlannerModel::kLipm : walking::PlannerModel::kPointMass;
  if (options_.value_weight >= 0.0) c->id.weights.value_function = options_.value_weight;
  walking::MiddleLevelConfig& m = c->walking.middle;
  m.strategy = options_.middle == "placement" ? walking::MiddleStrategy::kPlacement
               : options_.middle == "timing"  ? walking::MiddleStrategy::kTiming
               : options_.middle == "all"     ? walking::MiddleStrategy::kPlacementAndTiming
                                              : walking::MiddleStrategy::kOff;
  if (options_.middle_weight >= 0.0) m.placement_weight = options_.middle_weight;
  if (options_.middle != "off" && m.strategy == walking::MiddleStrategy::kOff) {
    *error = "--middle: unknown strategy '" + options_.middle + "'";
    return false;
  }
  walking::MotionCommand& cmd = c->walk_command;
  cmd = walking::MotionCommand{};
  if (!footsteps_.empty()) {
    cmd.kind = walking::MotionKind::kWalkFootsteps;
    cmd.footsteps = footsteps_;
  } else {
    cmd.kind = walking::MotionKind::kWalkVelocity;
    cmd.velocity = walking::VelocityCommand{options_.speed_mps, options_.lateral_mps, options_.turn_radps,
                                            options_.step_time_s};
    cmd.distance_m = options_.distance_m;
  }
  c->walk_command_t_s = options_.command_t_s;
  if (c->behaviour != controller::BehaviourKind::kWalk || !Ok(walking::ValidateWalkingConfig(c->walking))) {
    *error = "the walking configuration is invalid";
    return false;
  }
  return true;
}

bool WalkScenario::PlainForwardWalk() const {
  return footsteps_.empty() && options_.lateral_mps == 0.0 && options_.turn_radps == 0.0 &&
         options_.step_time_s == 0.0 && options_.distance_m == 0.0 && options_.planner == "point_mass" &&
         options_.value_weight < 0.0 && options_.command_t_s == 0.0 && options_.middle == "off" && options_.middle_weight < 0.0 && options_.speed_mps >= 0.0;
}

void WalkScenario::Report(const controller::Controller& c) {
  const controller::Controller::WalkCommandResult& r = c.walk_command_result();
  if (reported_ || !r.sent) return;
  reported_ = true;
  const walking::MotionKind kind = c.config().walk_command.kind;
  char buf[320];
  const Status s = r.check.status;
  if (Ok(s)) {
    char sat[160];
    walking::FormatSaturation(r.check.saturated, sat, sizeof sat);
    std::snprintf(buf, sizeof buf, "%s command accepted at t = %.3f s; saturated to the limits: %s (%d values)",
                  walking::MotionKindName(kind), r.t_s, sat, r.check.saturated_values);
  } else {
    char where[48] = "";
    if (r.check.error_index >= 0) std::snprintf(where, sizeof where, " at footstep %d", r.check.error_index + 1);
    std::snprintf(buf, sizeof buf, "%s command REJECTED at t = %.3f s (%s): %s%s; the robot keeps standing",
                  walking::MotionKindName(kind), r.t_s, StatusName(s), walking::CommandErrorName(r.check.error), where);
  }
  figures_.command_message = buf;
  std::printf("sim: %s\n", buf);
  std::fflush(stdout);
}

void WalkScenario::AfterTick(const controller::Controller& c, const OdeWorld& world, int pelvis_link,
                             const int sole_link[2], double t_s) {
  Report(c);
  const Vec3 pelvis = world.LinkPose(pelvis_link).translation();
  const Vec2 pelvis_ctl = pelvis.head<2>() - frame_offset_;
  if (pelvis.z() < 0.6) figures_.fell = true;
  const walking::WalkingBehaviour& w = c.walking();
  if (c.walk_command_result().sent && !have_start_) {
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
    figures_.average_speed_mps = figures_.distance_m / (figures_.walk_end_t_s - figures_.walk_start_t_s);
  }
}

std::vector<std::string> WalkScenario::LogColumns() {
  return {"walk_mode",  "walk_phase", "walk_steps", "com_plan_x", "com_plan_y", "com_plan_z", "cop_plan_x",
          "cop_plan_y", "step_x",     "step_y",     "step_yaw",   "l_foot_ref_x", "l_foot_ref_y", "l_foot_ref_z",
          "r_foot_ref_x", "r_foot_ref_y", "r_foot_ref_z", "plan_off_x", "plan_off_y", "plan_alpha", "plans",
          "plan_misses", "step_adj_x", "step_adj_y", "step_td"};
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
                      static_cast<double>(w.planner().stats().missed),
                      w.placement_adjustment().x(),
                      w.placement_adjustment().y(),
                      w.middle_output().touchdown_s};
  for (double x : v) (*row)[(*k)++] = x;
}

}  // namespace fw::sim
