// interim_joint_law.cc: ID output -> actuator impedance commands (see the header).
#include "firmware/controller/interim_joint_law.h"

#include <cmath>
#include <string_view>

namespace fw::controller {

Status MakeDefaultInterimJointGains(InterimJointGains* gains) {
  InterimJointGains g;
  for (int j = 0; j < wbc::kNumJoints; ++j) {
    const model::JointInfo& info = RobotModel::kJoints[static_cast<std::size_t>(j)];
    const std::string_view name = info.name;
    const double effort = std::isfinite(info.effort_limit) ? info.effort_limit : 100.0;
    const bool velocity_loop = name.find("_leg_") != std::string_view::npos || name.rfind("back_", 0) == 0;
    g.integrate_velocity[static_cast<std::size_t>(j)] = velocity_loop;
    if (velocity_loop) {
      g.kp_Nm_per_rad[j] = 0.0;
      g.kd_Nms_per_rad[j] = 0.02 * effort;
    } else {
      g.kp_Nm_per_rad[j] = effort / 0.5;
      g.kd_Nms_per_rad[j] = 0.0125 * g.kp_Nm_per_rad[j];
    }
  }
  *gains = g;
  return Status::kOk;
}

void InterimJointLaw::Step(const wbc::JointVec& qdd, const wbc::JointVec& tau_Nm, const wbc::JointVec& q_rad,
                           const wbc::JointVec& qd_radps, const wbc::JointVec& q_ref_rad, hal::CommandFrame* out) {
  const double a = gains_.alpha;
  qd_d_ = a * (qd_d_ + qdd * gains_.dt_s) + (1.0 - a) * qd_radps;  // Eq. 4.1
  out->motors_enabled = true;
  out->num_joints = static_cast<std::uint16_t>(wbc::kNumJoints);
  for (int j = 0; j < wbc::kNumJoints; ++j) {
    hal::JointCommand& c = out->joints[static_cast<std::size_t>(j)];
    const bool vel = gains_.integrate_velocity[static_cast<std::size_t>(j)];
    c.q_rad = vel ? q_rad[j] : q_ref_rad[j];
    c.qd_radps = vel ? qd_d_[j] : 0.0;
    c.kp_Nm_per_rad = gains_.kp_Nm_per_rad[j];
    c.kd_Nms_per_rad = gains_.kd_Nms_per_rad[j];
    c.tau_ff_Nm = tau_Nm[j];
  }
}

}  // namespace fw::controller
