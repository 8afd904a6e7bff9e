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
  if (Ok(s)) s = walking::MakeDefaultWalkingConfig(&c.walking);
  if (!Ok(s)) return s;
  c.id.dt_s = c.estimator.dt_s;
  c.joint.dt_s = c.estimator.dt_s;
  *config = c;
  return Status::kOk;
}

const char* ControllerModeName(ControllerMode mode) {
  switch (mode) {
    case ControllerMode::kUnconfigured: return "unconfigured";
    case ControllerMode::kStartup: return "startup";
    case ControllerMode::kHandover: return "handover";
    case ControllerMode::kBalance: return "balance";
    case ControllerMode::kFallback: return "fallback";
  }
  return "unknown";
}

Status Controller::Configure(const ControllerConfig& config) {
  configured_ = false;
  mode_ = ControllerMode::kUnconfigured;
  const double times[] = {config.startup_hold_s, config.handover_s, config.comp_ramp_s};
  for (double t : times) {
    if (!std::isfinite(t) || t < 0.0) return Status::kInvalidInput;
  }
  if (config.max_qp_failure_ticks < 0 || config.max_estimator_invalid_ticks < 0 ||
      !Ok(ValidateJointStageConfig(config.joint))) {
    return Status::kInvalidInput;
  }
  Status s = estimator_.Configure(config.estimator);
  if (Ok(s)) s = id_.Configure(config.id);
  if (Ok(s)) s = hold_.Configure(config.hold);
  if (Ok(s)) s = balance_.Configure(config.balance, config.id);
  if (Ok(s) && config.walking_enabled) s = walking_.Configure(config.walking, config.id);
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
  estimator_.Reset();
  est_ = estimation::EstimatorOutput{};
  id_.Reset();
  id_out_ = wbc::IdOutput{};
  hold_.Reset();
  (void)balance_.Configure(config_.balance, config_.id);
  if (config_.walking_enabled) (void)walking_.Configure(config_.walking, config_.id);
  applied_force_.setZero();
  applied_offset_.setZero();
}

void Controller::BeginHandover(const hal::SensorFrame& sensors, double t_s) {
  (void)dyn_.Update(est_.q, est_.v);
  // Eq. 3.28 references from the measurements, so the first QP starts from what the joints and
  // feet carry now; both soles supporting.
  wbc::JointVec tau = wbc::JointVec::Zero();
  for (int j = 0; j < wbc::kNumJoints; ++j) tau[j] = sensors.joints[static_cast<std::size_t>(j)].tau_Nm;
  wbc::WrenchVec wrench = wbc::WrenchVec::Zero();
  for (int c = 0; c < wbc::kNumContacts; ++c) {
    const hal::WrenchMeasurement& m = sensors.foot_wrench[static_cast<std::size_t>(c)];
    Mat3 r;
    Vec3 p;
    (void)dyn_.FramePlacement(config_.id.contacts[static_cast<std::size_t>(c)].frame, &r, &p);
    wrench.segment<3>(6 * c) = r * Vec3(m.force_N[0], m.force_N[1], m.force_N[2]);
    wrench.segment<3>(6 * c + 3) = r * Vec3(m.torque_Nm[0], m.torque_Nm[1], m.torque_Nm[2]);
  }
  id_.Reset();
  id_.Seed(tau, wrench, {1.0, 1.0});
  joint_stage_.Reset(est_.v.tail<wbc::kNumJoints>());
  if (config_.walking_enabled) {
    walking_.Start(dyn_, t_s);
  } else {
    balance_.Start(dyn_, t_s);
  }
  stats_.handover_t_s = t_s;
  mode_ = ControllerMode::kHandover;
}

void Controller::EnterFallback(FallbackReason reason, double t_s) {
  mode_ = ControllerMode::kFallback;
  ++stats_.fallbacks;
  stats_.fallback_reason = reason;
  stats_.fallback_t_s = t_s;
  hold_.Reset();  // ramps from the measured posture to the standing posture
}

Status Controller::WholeBodyTick(double t_s) {
  (void)dyn_.Update(est_.q, est_.v);
  Hook(ControllerStage::kModelDone);
  if (config_.walking_enabled) {
    walking::WalkingInput in;
    in.foot_fz_N = est_.foot_fz_N;
    in.external_force_N = est_.com_offset.force_world_N;
    in.com_offset_m = est_.com_offset.offset_world_m;
    in.estimate_valid = est_.com_offset.valid;
    walking_.Step(dyn_, est_.q, in, t_s, &targets_);
  } else {
    balance_.Step(dyn_, est_.q, t_s, &targets_);
  }
  // Thesis 3.7: treat the CoM offset as a force at the CoM (Eq. 3.45) and lean into it.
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

  (void)id_.Assemble(dyn_, est_.q, est_.v, targets_);
  Hook(ControllerStage::kAssemblyDone);
  const Status s = id_.SolveAssembled(&id_out_);
  Hook(ControllerStage::kSolveDone);
  ++stats_.wbc_ticks;
  stats_.last_qp_status = s;
  if (!Ok(s)) ++stats_.qp_failure_ticks;
  if (id_out_.consecutive_failures > stats_.max_consecutive_qp_failures) {
    stats_.max_consecutive_qp_failures = id_out_.consecutive_failures;
  }
  const Status js = joint_stage_.Step(id_out_.qdd.tail<wbc::kNumJoints>(), id_out_.tau_Nm,
                                      est_.q.tail<wbc::kNumJoints>(), est_.v.tail<wbc::kNumJoints>(),
                                      est_.joint_tau_Nm, targets_.joint_q_ref_rad, &wbc_cmd_);
  return Ok(s) ? js : s;
}

Status Controller::SetMotionCommand(const walking::MotionCommand& command, walking::CommandCheck* check) {
  if (!configured_ || !config_.walking_enabled) {
    *check = walking::CommandCheck{};
    check->status = Status::kNotReady;
    return Status::kNotReady;
  }
  return walking_.SetCommand(command, check);
}

bool Controller::PlannerWorkPending() const { return configured_ && config_.walking_enabled && walking_.PlannerWorkPending(); }

bool Controller::RunPlannerWork() {
  if (!PlannerWorkPending()) return false;
  walking_.RunPlannerWork();
  return true;
}

Status Controller::Step(const hal::SensorFrame& sensors, hal::TimeNs t_ns, hal::CommandFrame& out) {
  Hook(ControllerStage::kTickStart);
  if (!configured_) {
    out = hal::CommandFrame{};
    Hook(ControllerStage::kTickEnd);
    return Status::kNotReady;
  }
  const double t_s = static_cast<double>(t_ns) * 1e-9;
  ++stats_.ticks;
  (void)estimator_.Step(sensors, &est_);
  Hook(ControllerStage::kEstimatorDone);
  if (est_.health.valid) {
    estimator_invalid_run_ = 0;
  } else {
    ++estimator_invalid_run_;
    ++stats_.estimator_invalid_ticks;
  }

  Status status = Status::kOk;
  switch (mode_) {
    case ControllerMode::kStartup: {
      status = hold_.Step(sensors, t_s, &hold_cmd_);
      out = hold_cmd_;
      if (hold_.phase() == behaviour::HoldPosture::Phase::kHolding) {
        if (holding_since_s_ < 0.0) holding_since_s_ = t_s;
      } else {
        holding_since_s_ = -1.0;
      }
      const bool ready = config_.balance_enabled && holding_since_s_ >= 0.0 &&
                         t_s - holding_since_s_ >= config_.startup_hold_s && est_.health.valid &&
                         est_.contact == estimation::ContactState::kDouble;
      if (ready) BeginHandover(sensors, t_s);
      break;
    }
    case ControllerMode::kHandover:
    case ControllerMode::kBalance: {
      status = WholeBodyTick(t_s);
      if (id_out_.consecutive_failures > config_.max_qp_failure_ticks) {
        EnterFallback(FallbackReason::kQpFailure, t_s);
      } else if (estimator_invalid_run_ > config_.max_estimator_invalid_ticks) {
        EnterFallback(FallbackReason::kEstimatorInvalid, t_s);
      }
      if (mode_ == ControllerMode::kFallback) {
        (void)hold_.Step(sensors, t_s, &hold_cmd_);
        out = hold_cmd_;
      } else if (mode_ == ControllerMode::kHandover) {
        (void)hold_.Step(sensors, t_s, &hold_cmd_);
        const double beta = config_.handover_s > 0.0 ? (t_s - stats_.handover_t_s) / config_.handover_s : 1.0;
        BlendCommands(hold_cmd_, wbc_cmd_, beta, &out);
        if (beta >= 1.0) mode_ = ControllerMode::kBalance;
      } else {
        out = wbc_cmd_;
      }
      break;
    }
    case ControllerMode::kFallback:
      status = hold_.Step(sensors, t_s, &hold_cmd_);
      out = hold_cmd_;
      break;
    case ControllerMode::kUnconfigured:
      out = hal::CommandFrame{};
      status = Status::kNotReady;
      break;
  }
  Hook(ControllerStage::kTickEnd);
  return status;
}

}  // namespace fw::controller
