// controller.cc: the top-level controller's modes and per-tick pipeline.
#include "firmware/controller/controller.h"

#include <cmath>

#include "firmware/behaviour/standing_posture.h"
#include "firmware/controller/command_blend.h"

namespace fw::controller {

Status MakeDefaultControllerConfig(behaviour::BalanceTask task, ControllerConfig* config) {
  ControllerConfig c;
  Status s = estimation::MakeDefaultEstimatorConfig(&c.estimator);
  if (Ok(s)) s = wbc::MakeDefaultIdParams(&c.id);
  if (Ok(s)) s = behaviour::MakeStandingHoldConfig(&c.hold);
  if (Ok(s)) s = behaviour::MakeDefaultBalanceConfig(task, &c.balance);
  if (Ok(s)) s = MakeDefaultJointStageConfig(&c.joint);
  if (Ok(s)) s = manipulation::MakeDefaultManipulationConfig(&c.manipulation);
  if (Ok(s)) s = walking::MakeDefaultWalkingConfig(&c.walking);
  if (Ok(s)) s = estimation::MakeDefaultModelErrorForceConfig(&c.model_error);
  if (Ok(s)) s = estimation::MakeDefaultDelayPredictorConfig(&c.delay);
  if (!Ok(s)) return s;
  c.delay.dt_s = c.estimator.dt_s;
  c.model_error.dt_s = c.estimator.dt_s;
  for (std::size_t k = 0; k < c.model_error.sole_frames.size(); ++k) c.model_error.sole_frames[k] = c.id.contacts[k].frame;
  c.id.dt_s = c.estimator.dt_s;
  c.joint.dt_s = c.estimator.dt_s;
  c.manipulation.ik.dt_s = c.estimator.dt_s;
  c.manipulation.force.dt_s = c.estimator.dt_s;
  c.manipulation.com_offset_ramp_s = c.comp_ramp_s;
  c.fall.gravity_mps2 = c.estimator.gravity_mps2;
  *config = c;
  return Status::kOk;
}

const char* BehaviourKindName(BehaviourKind kind) {
  switch (kind) {
    case BehaviourKind::kStand: return "stand";
    case BehaviourKind::kManipulate: return "manipulate";
    case BehaviourKind::kWalk: return "walk";
  }
  return "unknown";
}

const char* ControllerModeName(ControllerMode mode) {
  switch (mode) {
    case ControllerMode::kUnconfigured: return "unconfigured";
    case ControllerMode::kStartup: return "startup";
    case ControllerMode::kHandover: return "handover";
    case ControllerMode::kBalance: return "balance";
    case ControllerMode::kFallback: return "fallback";
    case ControllerMode::kStopped: return "stopped";
  }
  return "unknown";
}

Status Controller::Configure(const ControllerConfig& config) {
  configured_ = false;
  mode_ = ControllerMode::kUnconfigured;
  const double times[] = {config.startup_hold_s, config.handover_s, config.comp_ramp_s, config.model_error_start_s};
  for (double t : times) {
    if (!std::isfinite(t) || t < 0.0) return Status::kInvalidInput;
  }
  if (config.max_qp_failure_ticks < 0 || config.max_estimator_invalid_ticks < 0 ||
      !Ok(ValidateJointStageConfig(config.joint))) {
    return Status::kInvalidInput;
  }
  switch (config.behaviour) {
    case BehaviourKind::kStand: active_ = &balance_; break;
    case BehaviourKind::kManipulate: active_ = &manipulate_; break;
    case BehaviourKind::kWalk: active_ = &walking_; break;
    default: return Status::kInvalidInput;
  }
  // Manipulating, the ID tracks the IK's configuration stiffly (Eq. 4.5, ManipulationConfig).
  wbc::IdParams id_params = config.id;
  const bool manipulate = config.behaviour == BehaviourKind::kManipulate;
  if (manipulate) manipulation::ApplyManipulationIdParams(config.manipulation, &id_params);
  Status s = estimator_.Configure(config.estimator);
  if (Ok(s)) s = id_.Configure(id_params);
  if (Ok(s)) s = hold_.Configure(config.hold);
  if (Ok(s)) s = balance_.Configure(config.balance, config.id);
  if (Ok(s) && manipulate) s = manipulate_.Configure(config.manipulation);
  const bool recovery = config.recovery.enabled && config.behaviour == BehaviourKind::kStand;
  if (config.recovery.enabled && !recovery) return Status::kInvalidInput;  // recovery steps start from standing
  if (Ok(s) && recovery) s = walking::ValidateRecoveryConfig(config.recovery);
  if (Ok(s) && (config.behaviour == BehaviourKind::kWalk || recovery)) s = walking_.Configure(config.walking, config.id);
  if (Ok(s) && config.behaviour == BehaviourKind::kWalk && config.walk_command.kind != walking::MotionKind::kNone) {
    s = std::isfinite(config.walk_command_t_s) ? Status::kOk : Status::kInvalidInput;
  }
  if (Ok(s)) s = fall_.Configure(config.fall, config.id);
  if (Ok(s)) s = model_error_.Configure(config.model_error);
  if (Ok(s)) s = delay_.Configure(config.delay);
  if (!Ok(s)) return s;
  config_ = config;
  joint_stage_.Configure(config.joint);
  dyn_.SetGravity(Vec3(0.0, 0.0, -config.estimator.gravity_mps2));
  configured_ = true;
  Reset();
  return Status::kOk;
}

void Controller::Reset() {
  if (!configured_) return;
  mode_ = ControllerMode::kStartup;
  stats_ = ControllerStats{};
  holding_since_s_ = -1.0;
  comp_valid_since_s_ = -1.0;
  estimator_invalid_run_ = 0;
  foot_invalid_run_ = 0;
  estimator_.Reset();
  est_ = estimation::EstimatorOutput{};
  id_.Reset();
  id_out_ = wbc::IdOutput{};
  hold_.Reset();
  fall_.Reset();
  IgnoreStatus(balance_.Configure(config_.balance, config_.id), "the same configuration was accepted in Configure");
  if (config_.behaviour == BehaviourKind::kManipulate) {
    IgnoreStatus(manipulate_.Configure(config_.manipulation), "the same configuration was accepted in Configure");
  }
  if (walking_configured()) {
    IgnoreStatus(walking_.Configure(config_.walking, config_.id), "the same configuration was accepted in Configure");
  }
  if (config_.behaviour == BehaviourKind::kStand) active_ = &balance_;  // a recovery in progress ends
  walk_command_result_ = WalkCommandResult{};
  recovery_stats_ = RecoveryStats{};
  recovery_armed_s_ = 0.0;
  recovery_fire_since_s_ = -1.0;
  applied_force_.setZero();
  applied_offset_.setZero();
  model_error_.Reset();
  model_error_since_s_ = -1.0;
  applied_h_offset_.setZero();
  delay_.Reset();
  control_est_ = &est_;
}

Status Controller::BeginHandover(const hal::SensorFrame& sensors, double t_s) {
  Status s = dyn_.Update(est_.q, est_.v);
  // Eq. 3.28 references from the measurements, so the first QP starts from what the joints and
  // feet carry now; both soles supporting.
  wbc::JointVec tau = wbc::JointVec::Zero();
  for (int j = 0; j < wbc::kNumJoints; ++j) tau[j] = sensors.joints[static_cast<std::size_t>(j)].tau_Nm;
  wbc::WrenchVec wrench = wbc::WrenchVec::Zero();
  for (int c = 0; c < wbc::kNumContacts; ++c) {
    const hal::WrenchMeasurement& m = sensors.foot_wrench[static_cast<std::size_t>(c)];
    Mat3 r = Mat3::Identity();
    Vec3 p = Vec3::Zero();
    const Status fs = dyn_.FramePlacement(config_.id.contacts[static_cast<std::size_t>(c)].frame, &r, &p);
    if (Ok(s)) s = fs;
    wrench.segment<3>(6 * c) = r * Vec3(m.force_N[0], m.force_N[1], m.force_N[2]);
    wrench.segment<3>(6 * c + 3) = r * Vec3(m.torque_Nm[0], m.torque_Nm[1], m.torque_Nm[2]);
  }
  id_.Reset();
  id_.Seed(tau, wrench, {1.0, 1.0});
  fall_.Reset();  // the pelvis height of the first whole-body tick is the reference
  model_error_.Reset();
  model_error_since_s_ = -1.0;
  joint_stage_.Reset(est_.v.tail<wbc::kNumJoints>());
  const Status bs = active_->Start(Context(t_s));
  if (Ok(s)) s = bs;
  stats_.handover_t_s = t_s;
  recovery_armed_s_ = t_s + config_.handover_s + config_.recovery.arm_delay_s;
  mode_ = ControllerMode::kHandover;
  return s;
}

// Damping on every joint: the hold posture's damping gains, no stiffness, no torque.
void Controller::StopCommand(hal::CommandFrame* out) const {
  *out = hal::CommandFrame{};
  out->num_joints = static_cast<std::uint16_t>(wbc::kNumJoints);
  out->motors_enabled = true;
  for (std::size_t j = 0; j < static_cast<std::size_t>(wbc::kNumJoints); ++j) {
    out->joints[j].kd_Nms_per_rad = config_.hold.kd_Nms_per_rad[j];
  }
}

void Controller::EnterFallback(FallbackReason reason, double t_s) {
  mode_ = ControllerMode::kFallback;
  ++stats_.fallbacks;
  stats_.fallback_reason = reason;
  stats_.fallback_t_s = t_s;
  hold_.Reset();  // ramps from the measured posture to the standing posture
}

// Thesis 3.7: treat the CoM offset as a force at the CoM (Eq. 3.45) and lean into it, ramped in
// over comp_ramp_s once the estimate is valid.
void Controller::ApplyCompensation(double t_s) {
  const estimation::ComOffsetOutput& co = est_.com_offset;
  if (co.valid && co.force_world_N.allFinite() && co.offset_world_m.allFinite()) {
    if (comp_valid_since_s_ < 0.0) comp_valid_since_s_ = t_s;
  } else {
    comp_valid_since_s_ = -1.0;
  }
  double ramp = 0.0;
  if (comp_valid_since_s_ >= 0.0) {
    ramp = config_.comp_ramp_s > 0.0 ? std::fmin(1.0, (t_s - comp_valid_since_s_) / config_.comp_ramp_s) : 1.0;
  }
  applied_force_ = config_.force_compensation ? Vec3(ramp * co.force_world_N) : Vec3::Zero();
  applied_offset_ = config_.offset_com_target ? Vec3(ramp * co.offset_world_m) : Vec3::Zero();
  applied_force_.z() = 0.0;
  applied_offset_.z() = 0.0;
  targets_.external_force_N = applied_force_;
  targets_.com_pos_m -= applied_offset_;
}

// Thesis 6.2.3: the Eq. 6.4 residual force, filtered and health-checked by the estimator, added
// to h (IdTargets::h_offset), ramped in like the 3.7 compensation. dyn_ is at (est_.q, est_.v).
void Controller::ApplyModelErrorCompensation(const hal::SensorFrame& sensors, double t_s) {
  applied_h_offset_.setZero();
  if (!config_.model_error_compensation) return;
  IgnoreStatus(model_error_.Update(dyn_, est_, sensors), "healthy() says whether the estimate may be applied");
  if (model_error_.healthy() && t_s >= config_.model_error_start_s) {
    if (model_error_since_s_ < 0.0) model_error_since_s_ = t_s;
  } else {
    model_error_since_s_ = -1.0;
  }
  if (model_error_since_s_ < 0.0) return;
  const double ramp =
      config_.comp_ramp_s > 0.0 ? std::fmin(1.0, (t_s - model_error_since_s_) / config_.comp_ramp_s) : 1.0;
  applied_h_offset_ = ramp * model_error_.tau_err();
  targets_.h_offset = applied_h_offset_;
}

// The gait detects touchdown and the estimator anchors feet with the foot F/T sensors: walking on
// with one unusable would step blind (the simulated robot fell within 0.5-1 s of a stuck sensor
// while walking). The walk stops: it finishes the step in progress and its closing step (from
// 0.4 m/s the capture point lies beyond the front foot, so stopping in the double support fell),
// with the blind foot's contact taken from the plan (SetPlannedContact) and a blind swing foot's
// touchdown declared missed by the gait. Standing balance does not need the sensors (it keeps
// standing with one F/T stuck or NaN).
void Controller::StopWalkingOnFootSensorFault(double t_s) {
  if (stats_.foot_sensor_stop_t_s >= 0.0) return;
  foot_invalid_run_ = (est_.health.flags & estimation::kFlagFootInvalid) != 0 ? foot_invalid_run_ + 1 : 0;
  if (foot_invalid_run_ <= config_.max_estimator_invalid_ticks) return;
  stats_.foot_sensor_stop_t_s = t_s;
  walking::MotionCommand stop;
  stop.kind = walking::MotionKind::kStop;
  walking::CommandCheck check;
  IgnoreStatus(walking_.SetCommand(stop, &check), "a stop is always accepted once the walk has started");
}

Status Controller::SetMotionCommand(const walking::MotionCommand& command, walking::CommandCheck* check) {
  const bool whole_body = mode_ == ControllerMode::kHandover || mode_ == ControllerMode::kBalance;
  const bool stop = command.kind == walking::MotionKind::kStand || command.kind == walking::MotionKind::kStop;
  if (!configured_ || config_.behaviour != BehaviourKind::kWalk || !whole_body ||
      (stats_.foot_sensor_stop_t_s >= 0.0 && !stop)) {
    *check = walking::CommandCheck{};
    check->status = Status::kNotReady;
    return Status::kNotReady;
  }
  return walking_.SetCommand(command, check);
}

bool Controller::PlannerWorkPending() const {
  return configured_ && walking_configured() && walking_.PlannerWorkPending();
}

bool Controller::RunPlannerWork() {
  if (!PlannerWorkPending()) return false;
  walking_.RunPlannerWork(probe_);
  return true;
}

// Model terms, behaviour targets, ID QP (assembly and solve); the joint law follows in Step.
Status Controller::WholeBodyTick(const hal::SensorFrame& sensors, double t_s) {
  Status model = Status::kOk;
  {
    const probe::Scope mark(probe_, probe::Component::kModelTerms);
    // Thesis 6.2.4: control the state the command will meet; a failed prediction leaves the
    // estimate in predicted_est_ (counted in the predictor's stats).
    if (config_.delay_compensation) {
      IgnoreStatus(delay_.Predict(est_, &predicted_est_), "counted in delay_predictor().stats()");
      control_est_ = &predicted_est_;
    }
    model = dyn_.Update(control_est_->q, control_est_->v);
  }
  {
    const probe::Scope mark(probe_, probe::Component::kBehaviour);
    if (config_.recovery.enabled) SelectBehaviour(t_s);
    IgnoreStatus(active_->Step(Context(t_s), &targets_),
                 "the targets are complete whatever the status; the QP status below decides the fallback");
    estimator_.SetPlannedContact(targets_.in_contact);  // for a blind foot from the next tick on
  }
  {
    const probe::Scope mark(probe_, probe::Component::kCostAssembly);
    ApplyCompensation(t_s);
    ApplyModelErrorCompensation(sensors, t_s);
    // Assemble's failure (non-finite targets or state) is returned again by SolveAssembled.
    IgnoreStatus(id_.Assemble(dyn_, control_est_->q, control_est_->v, targets_), "SolveAssembled returns the assembly's failure");
  }
  Status s;
  {
    const probe::Scope mark(probe_, probe::Component::kQpSolve);
    s = id_.SolveAssembled(&id_out_);
  }
  ++stats_.wbc_ticks;
  stats_.last_qp_status = s;
  probe_.Count(probe::Counter::kQpIterations, id_out_.qp_iterations);
  if (!Ok(s)) ++stats_.qp_failure_ticks;
  if (id_out_.consecutive_failures > stats_.max_consecutive_qp_failures) {
    stats_.max_consecutive_qp_failures = id_out_.consecutive_failures;
  }
  return Ok(model) ? s : model;
}

// The active mode's commands for this tick (after the estimator).
Status Controller::ModeTick(const hal::SensorFrame& sensors, double t_s, hal::CommandFrame* out) {
  Status status = Status::kOk;
  switch (mode_) {
    case ControllerMode::kStartup: {
      {
        const probe::Scope mark(probe_, probe::Component::kBehaviour);
        status = hold_.Step(sensors, t_s, &hold_cmd_);
      }
      *out = hold_cmd_;
      if (hold_.phase() == behaviour::HoldPosture::Phase::kHolding) {
        if (holding_since_s_ < 0.0) holding_since_s_ = t_s;
      } else {
        holding_since_s_ = -1.0;
      }
      const bool ready = config_.balance_enabled && holding_since_s_ >= 0.0 &&
                         t_s - holding_since_s_ >= config_.startup_hold_s && est_.health.valid &&
                         est_.contact == estimation::ContactState::kDouble;
      if (ready) {
        // A failed start (an invalid frame in the ID parameters) shows in the first QP.
        IgnoreStatus(BeginHandover(sensors, t_s), "the first whole-body tick reports the failure");
      }
      break;
    }
    case ControllerMode::kHandover:
    case ControllerMode::kBalance: {
      if (config_.behaviour == BehaviourKind::kWalk) StopWalkingOnFootSensorFault(t_s);
      if (mode_ == ControllerMode::kBalance && !walk_command_result_.sent && stats_.foot_sensor_stop_t_s < 0.0 &&
          config_.walk_command.kind != walking::MotionKind::kNone && config_.behaviour == BehaviourKind::kWalk &&
          t_s >= config_.walk_command_t_s) {
        walk_command_result_.sent = true;
        walk_command_result_.t_s = t_s;
        IgnoreStatus(walking_.SetCommand(config_.walk_command, &walk_command_result_.check),
                     "the outcome is in walk_command_result(); a rejected command leaves the robot standing");
      }
      status = WholeBodyTick(sensors, t_s);
      const probe::Scope mark(probe_, probe::Component::kJointLaw);
      const Status js = joint_stage_.Step(id_out_.qdd.tail<wbc::kNumJoints>(), id_out_.tau_Nm,
                                          control_est_->q.tail<wbc::kNumJoints>(), control_est_->v.tail<wbc::kNumJoints>(),
                                          est_.joint_tau_Nm, targets_.joint_q_ref_rad, &wbc_cmd_);
      if (Ok(status)) status = js;
      const bool support_planned = targets_.in_contact[0] || targets_.in_contact[1];
      const FallReason fall = fall_.Update(est_, dyn_, support_planned);
      if (fall != FallReason::kNone) {
        mode_ = ControllerMode::kStopped;
        stats_.stop_reason = fall;
        stats_.stop_t_s = t_s;
        StopCommand(out);
        break;
      }
      if (id_out_.consecutive_failures > config_.max_qp_failure_ticks) {
        EnterFallback(FallbackReason::kQpFailure, t_s);
      } else if (estimator_invalid_run_ > config_.max_estimator_invalid_ticks) {
        EnterFallback(FallbackReason::kEstimatorInvalid, t_s);
      }
      // The hold posture runs in hand-over (to blend from) and from the first fallback tick; its
      // status is the start-up's, already reported.
      if (mode_ == ControllerMode::kFallback) {
        IgnoreStatus(hold_.Step(sensors, t_s, &hold_cmd_), "the fallback's reason is the QP's or estimator's status");
        *out = hold_cmd_;
      } else if (mode_ == ControllerMode::kHandover) {
        IgnoreStatus(hold_.Step(sensors, t_s, &hold_cmd_), "the hold posture ran in start-up with the same inputs");
        const double beta = config_.handover_s > 0.0 ? (t_s - stats_.handover_t_s) / config_.handover_s : 1.0;
        BlendCommands(hold_cmd_, wbc_cmd_, beta, out);
        if (beta >= 1.0) mode_ = ControllerMode::kBalance;
      } else {
        *out = wbc_cmd_;
      }
      break;
    }
    case ControllerMode::kFallback: {
      const probe::Scope mark(probe_, probe::Component::kBehaviour);
      status = hold_.Step(sensors, t_s, &hold_cmd_);
      *out = hold_cmd_;
      break;
    }
    case ControllerMode::kStopped:
      StopCommand(out);
      break;
    case ControllerMode::kUnconfigured:
      *out = hal::CommandFrame{};
      status = Status::kNotReady;
      break;
  }
  return status;
}

Status Controller::Step(const hal::SensorFrame& sensors, hal::TimeNs t_ns, hal::CommandFrame* out) {
  if (out == nullptr) return Status::kInvalidInput;
  const probe::Scope tick(probe_, probe::Component::kTick);
  if (!configured_) {
    *out = hal::CommandFrame{};
    return Status::kNotReady;
  }
  const double t_s = hal::NsToSeconds(t_ns);
  ++stats_.ticks;
  {
    const probe::Scope mark(probe_, probe::Component::kEstimator);
    IgnoreStatus(estimator_.Step(sensors, &est_), "its outcome is est_.health.valid, which the mode logic checks");
  }
  if (est_.health.valid) {
    estimator_invalid_run_ = 0;
  } else {
    ++estimator_invalid_run_;
    ++stats_.estimator_invalid_ticks;
  }
  const Status status = ModeTick(sensors, t_s, out);
  if (config_.delay_compensation) delay_.Record(*out);  // the command in flight from now on
  return status;
}

}  // namespace fw::controller
