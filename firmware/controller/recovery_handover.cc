// recovery_handover.cc: the controller's behaviour hand-overs for recovery steps while
// standing (issue 15 item 4): standing balance -> walking (recovery footsteps) -> standing.
#include "firmware/controller/controller.h"

namespace fw::controller {

void ApplyRecoveryConfig(ControllerConfig* config) {
  config->recovery.enabled = true;
  walking::WalkingConfig& w = config->walking;
  // The foot placement QP of the walking loop re-optimises every recovery swing (thesis 5.2;
  // with it the liftoffs are not held back by the CoM error the push made).
  w.middle.strategy = walking::MiddleStrategy::kPlacement;
  // From the trigger to the first liftoff: the plan's weight transfer onto the stance foot.
  // 0.15 s: the walking default 0.8 s lets the capture point of a 100 N s push run 0.5 m out.
  w.first_transfer_s = 0.15;
  // Thesis 5.2.3: replans start from the estimated CoM state (the first plan starts from the
  // state at the trigger, which is still in the push: from the last plan's state the plan lagged
  // the CoM by 0.2 m at the first touchdown of a 130 N s forward push, measured).
  // The planner as the slower task, as for walking (RunPlannerWork after each tick).
  w.handoff.synchronous = false;
}

// The one place where the behaviour slot changes in whole-body control (kBalance only: never in
// the start-up blend, the fallback or after a stop; only for BehaviourKind::kStand, so never
// while manipulating or walking on command). dyn_ is at the estimate of this tick.
void Controller::SelectBehaviour(double t_s) {
  if (config_.behaviour != BehaviourKind::kStand || mode_ != ControllerMode::kBalance) return;
  RecoveryStats& rs = recovery_stats_;
  if (active_ == &walking_) {
    // The steps are done (the walk came to a stand, or its start plan was dropped): back to
    // the standing balance from where the robot is now.
    const walking::WalkMode m = walking_.mode();
    if (m != walking::WalkMode::kStanding && m != walking::WalkMode::kPaused) return;
    const Status s = balance_.Start(Context(t_s));
    if (!Ok(s)) {
      rs.last_status = s;
      ++rs.failures;
      return;  // the walking behaviour keeps standing the robot
    }
    active_ = &balance_;
    ++rs.completed;
    recovery_armed_s_ = t_s + config_.recovery.arm_delay_s;
    return;
  }
  // Standing on both feet (planned and estimated), armed.
  if (active_ != &balance_ || t_s < recovery_armed_s_ || !targets_.in_contact[0] || !targets_.in_contact[1] ||
      est_.contact != estimation::ContactState::kDouble) {
    return;
  }
  walking::RecoveryInput in;
  for (std::size_t k = 0; k < 2; ++k) {
    const wbc::ContactParams& cp = config_.id.contacts[k];
    Mat3 r;
    Vec3 p;
    const Status fs = dyn_.FramePlacement(cp.frame, &r, &p);
    if (!Ok(fs)) {
      rs.last_status = fs;
      ++rs.failures;
      return;
    }
    in.feet[k] = walking::FootPose{p, walking::YawOf(r)};
    in.soles[k] = walking::SoleRectangle{cp.x_min_m, cp.x_max_m, cp.y_min_m, cp.y_max_m};
  }
  const estimation::ComOffsetOutput& co = est_.com_offset;
  const Vec3 off = co.valid && co.offset_world_m.allFinite() ? co.offset_world_m : Vec3::Zero();
  in.com_m = dyn_.CoM() + off;
  in.com_vel_mps = dyn_.CoMVelocity();
  in.gravity_mps2 = config_.estimator.gravity_mps2;
  in.stance_width_m = config_.walking.stance_width_m;
  walking::RecoveryTriggerOutput trig;
  const Status ts = walking::EvaluateRecoveryTrigger(config_.recovery, in, &trig);
  if (!Ok(ts)) {
    rs.last_status = ts;
    ++rs.failures;
    return;
  }
  if (trig.excursion_m > rs.max_excursion_m || rs.max_excursion_m < -0.999) rs.max_excursion_m = trig.excursion_m;
  if (!trig.fire) {
    recovery_fire_since_s_ = -1.0;
    return;
  }
  if (recovery_fire_since_s_ < 0.0) {
    recovery_fire_since_s_ = t_s;
    ++rs.triggers;
  }
  if (t_s - recovery_fire_since_s_ < config_.recovery.confirm_s) return;
  recovery_fire_since_s_ = -1.0;
  rs.last_trigger_t_s = t_s;
  rs.last_capture_xy_m = trig.capture_xy_m;
  walking::FootstepList steps;
  walking::CommandCheck check;
  Status s = walking::PlanRecoverySteps(config_.recovery, in, config_.walking.limits, &steps);
  if (Ok(s)) s = walking_.StartRecovery(Context(t_s), steps, &check);
  rs.last_status = s;
  if (!Ok(s)) {
    ++rs.failures;
    recovery_armed_s_ = t_s + config_.recovery.arm_delay_s;  // not again every tick
    return;
  }
  ++rs.started;
  rs.last_first_step_xy_m = steps[0].pose.pos_m.head<2>();
  rs.steps_planned += static_cast<std::uint32_t>(steps.size());
  active_ = &walking_;
}

}  // namespace fw::controller
