// joint_stage.cc: ID output -> Eq. 3.46 servo commands (see the header).
#include "firmware/controller/joint_stage.h"

#include <cmath>
#include <string_view>

namespace fw::controller {
namespace {

// Step writes one hal::JointCommand per model joint into a CommandFrame: the model must fit the
// frame (model-gen refuses larger robots; a 42-joint header overflowed the frame, ASan found it).
static_assert(wbc::kNumJoints <= static_cast<int>(hal::kMaxJoints),
              "the robot model has more joints than hal::CommandFrame holds (hal::kMaxJoints)");
// Joints Step writes: the model's, bounded by the frame's capacity.
constexpr int kCommandJoints = wbc::kNumJoints < static_cast<int>(hal::kMaxJoints) ? wbc::kNumJoints
                                                                                  : static_cast<int>(hal::kMaxJoints);

}  // namespace

Status MakeDefaultJointStageConfig(JointStageConfig* config) {
  JointStageConfig c;
  for (int j = 0; j < wbc::kNumJoints; ++j) {
    const std::size_t i = static_cast<std::size_t>(j);
    const model::JointInfo& info = RobotModel::kJoints[i];
    if (!std::isfinite(info.effort_limit) || !(info.effort_limit > 0.0)) return Status::kInvalidInput;
    const bool leg = std::string_view(info.name).find("_leg_") != std::string_view::npos;
    joint::ServoGains& g = c.gains[i];
    c.integrate_velocity[i] = leg;
    if (leg) {
      g.kqp_Nm_per_rad = 0.0;
      g.kqd_Nms_per_rad = 0.1 * info.effort_limit;
    } else {
      g.kqp_Nm_per_rad = info.effort_limit / 0.5;
      g.kqd_Nms_per_rad = 0.0125 * g.kqp_Nm_per_rad;
    }
    g.ftaud = 1.0;
  }
  *config = c;
  return Status::kOk;
}

Status ValidateJointStageConfig(const JointStageConfig& c) {
  if (!std::isfinite(c.alpha) || c.alpha < 0.0 || c.alpha > 1.0 || !std::isfinite(c.dt_s) || !(c.dt_s > 0.0)) {
    return Status::kInvalidInput;
  }
  for (const joint::ServoGains& g : c.gains) {
    const double v[] = {g.kqp_Nm_per_rad, g.kqd_Nms_per_rad, g.fqd_Nms_per_rad, g.fqdd_Nms_per_rad,
                        g.ktaup,          g.ftaud,           g.fconst_Nm};
    for (double x : v) {
      if (!std::isfinite(x)) return Status::kInvalidInput;
    }
    if (g.kqp_Nm_per_rad < 0.0 || g.kqd_Nms_per_rad < 0.0) return Status::kInvalidInput;
  }
  return Status::kOk;
}

void JointStage::Reset(const wbc::JointVec& qd_radps) {
  for (int j = 0; j < wbc::kNumJoints; ++j) {
    integrators_[static_cast<std::size_t>(j)].Reset(std::isfinite(qd_radps[j]) ? qd_radps[j] : 0.0);
  }
}

Status JointStage::Step(const wbc::JointVec& qdd, const wbc::JointVec& tau_Nm, const wbc::JointVec& q_rad,
                        const wbc::JointVec& qd_radps, const wbc::JointVec& tau_meas_Nm,
                        const wbc::JointVec& q_ref_rad, hal::CommandFrame* out) {
  Status status = Status::kOk;
  out->motors_enabled = true;
  out->num_joints = static_cast<std::uint16_t>(kCommandJoints);
  for (int j = 0; j < kCommandJoints; ++j) {
    const std::size_t i = static_cast<std::size_t>(j);
    const bool vel = config_.integrate_velocity[i];
    joint::ServoTarget target;
    if (vel) {
      // Eq. 4.1; on bad input the integrator keeps its value (the status is reported).
      if (!Ok(integrators_[i].Step(qdd[j], qd_radps[j], config_.dt_s, config_.alpha))) status = Status::kInvalidInput;
      target.q_rad = q_rad[j];
      target.qd_radps = integrators_[i].value();
    } else {
      target.q_rad = q_ref_rad[j];
      target.qd_radps = 0.0;
    }
    target.tau_Nm = tau_Nm[j];
    const joint::ServoMeasurement meas{q_rad[j], qd_radps[j], tau_meas_Nm[j]};
    if (!Ok(joint::ServoCommand(config_.gains[i], target, meas, &out->joints[i]))) status = Status::kInvalidInput;
  }
  return status;
}

}  // namespace fw::controller
