// interim_joint_law.h: maps the whole-body ID output onto the actuator impedance commands
// (thesis 3.8 / 4.2): the ID torque feed-forward on every joint, a velocity loop towards the
// integrated ID acceleration (Eq. 4.1, alpha = 0.95) on the legs and back, position loops
// towards the posture on the arms and neck. Interim: the joint level proper (Eq. 3.46 with
// actuator-space gains, elasticity compensation) is firmware/joint/ (issue 6, est engineer);
// the controller switches to it when it lands.
#pragma once

#include <array>

#include "firmware/core/status.h"
#include "firmware/wbc/id_sizes.h"
#include "hal/command_frame.h"

namespace fw::controller {

struct InterimJointGains {
  // Per joint, model order: kp (N m / rad) towards q_ref, kd (N m s / rad) towards qd_d.
  wbc::JointVec kp_Nm_per_rad = wbc::JointVec::Zero();
  wbc::JointVec kd_Nms_per_rad = wbc::JointVec::Zero();
  // true: qd_d integrated from the ID acceleration (Eq. 4.1); false: qd_d = 0 (position loop).
  std::array<bool, wbc::kNumJoints> integrate_velocity{};
  double alpha = 0.95;   // Eq. 4.1
  double dt_s = 1e-3;
};

// Legs and back: kp 0, kd = 0.02 s x effort limit, velocity integrated; neck and arms: kp =
// effort / 0.5 rad, kd = 0.0125 s x kp, posture held. (Chosen in the ODE simulation.)
Status MakeDefaultInterimJointGains(InterimJointGains* gains);

class InterimJointLaw {
 public:
  void Configure(const InterimJointGains& gains) { gains_ = gains; }
  // Starts Eq. 4.1 from the measured joint rates.
  void Reset(const wbc::JointVec& qd_radps) { qd_d_ = qd_radps; }
  // One tick: qdd, tau from the ID; q, qd the estimated joint state; q_ref the posture.
  void Step(const wbc::JointVec& qdd, const wbc::JointVec& tau_Nm, const wbc::JointVec& q_rad,
            const wbc::JointVec& qd_radps, const wbc::JointVec& q_ref_rad, hal::CommandFrame* out);
  const wbc::JointVec& qd_desired() const { return qd_d_; }

 private:
  InterimJointGains gains_;
  wbc::JointVec qd_d_ = wbc::JointVec::Zero();
};

}  // namespace fw::controller
