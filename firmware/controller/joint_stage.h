// joint_stage.h: the controller's joint level: the whole-body ID output onto the actuator
// impedance commands through the joint servo law of thesis Eq. 3.46 (firmware/joint/servo_law.h)
// with the desired velocity integrated from the ID accelerations (Eq. 4.1, alpha = 0.95) on the
// legs (thesis 4.2: velocity loops on the legs and spine, position loops on the arms), the ID
// torque as tau_d (feed-forward) on every joint, and the posture as q_d on the position-loop
// joints.
#pragma once

#include <array>

#include "hal/status.h"
#include "firmware/joint/servo_law.h"
#include "firmware/wbc/id_sizes.h"
#include "hal/command_frame.h"

namespace fw::controller {

struct JointStageConfig {
  std::array<joint::ServoGains, wbc::kNumJoints> gains{};
  // true: velocity loop towards the Eq. 4.1 integral of the ID acceleration (q_d = measured q,
  // K_qp = 0 expected); false: position loop towards the posture reference (qd_d = 0).
  std::array<bool, wbc::kNumJoints> integrate_velocity{};
  double alpha = joint::kDesiredVelocityAlpha;
  double dt_s = 1e-3;
};

// Legs: velocity loop, K_qd = 0.1 s x effort limit; back, neck and arms: position loop, K_qp =
// effort / 0.5 rad, K_qd = 0.0125 s x K_qp; F_taud = 1 everywhere (the ID torque is fed
// forward), no torque feedback (the simulated actuators are torque sources). Gains chosen in the
// ODE simulation (pushes, mass mismatch); the thesis's Table 3.4 gains are valve gains of a
// hydraulic robot and do not transfer. kInvalidInput when the model lacks effort limits.
Status MakeDefaultJointStageConfig(JointStageConfig* config);
// kOk when every gain is finite and K_qp, K_qd >= 0, alpha in [0, 1], dt > 0.
Status ValidateJointStageConfig(const JointStageConfig& config);

class JointStage {
 public:
  void Configure(const JointStageConfig& config) { config_ = config; }
  // Starts Eq. 4.1 at the measured joint rates.
  void Reset(const wbc::JointVec& qd_radps);
  // One tick: qdd, tau from the ID; q, qd, tau_meas the estimated joint state and measured
  // torques; q_ref the posture. Writes every joint's command; kOk, or kInvalidInput when a
  // joint's inputs were not finite (that joint gets the servo law's limp-but-defined command).
  Status Step(const wbc::JointVec& qdd, const wbc::JointVec& tau_Nm, const wbc::JointVec& q_rad,
              const wbc::JointVec& qd_radps, const wbc::JointVec& tau_meas_Nm, const wbc::JointVec& q_ref_rad,
              hal::CommandFrame* out);
  double qd_desired(int joint) const { return integrators_[static_cast<std::size_t>(joint)].value(); }

 private:
  JointStageConfig config_;
  std::array<joint::DesiredVelocityIntegrator, wbc::kNumJoints> integrators_{};
};

}  // namespace fw::controller
