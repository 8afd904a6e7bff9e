// servo_law.h: the joint-level servo law of thesis Eq. 3.46 mapped onto the MIT-style actuator
// command (hal::JointCommand: tau = kp (q_d - q) + kd (qd_d - qd) + tau_ff), and the desired
// velocity integration of Eq. 4.1.
#pragma once

#include "hal/status.h"
#include "hal/command_frame.h"

namespace fw::joint {

// Gains of Eq. 3.46 for one joint, joint space (the "valve command" of the hydraulic Atlas is the
// actuator's torque command here):
//   tau_cmd = K_qp (q_d - q) + K_qd (qd_d - qd) + F_qd qd + F_qdd qd_d
//           + K_taup (tau_d - tau) + F_taud tau_d + F_const.
// K_qi (integral term) is not used (thesis: only K_qp, K_qd, K_taup, F_qd, F_const on the
// hydraulic joints). F_taud = 1 makes the desired torque a feed-forward of a torque source.
struct ServoGains {
  double kqp_Nm_per_rad = 0.0;
  double kqd_Nms_per_rad = 0.0;
  double fqd_Nms_per_rad = 0.0;     // velocity feed-forward on the measured rate (Eq. 3.46 F_qd)
  double fqdd_Nms_per_rad = 0.0;    // feed-forward on the desired rate
  double ktaup = 0.0;               // torque feedback, N m per N m of torque error
  double ftaud = 1.0;               // desired-torque feed-forward
  double fconst_Nm = 0.0;           // constant bias (and the cross terms of Eq. 3.52)
};

struct ServoTarget {
  double q_rad = 0.0;       // q_d
  double qd_radps = 0.0;    // qd_d
  double tau_Nm = 0.0;      // tau_d (inverse dynamics)
};

struct ServoMeasurement {
  double q_rad = 0.0;
  double qd_radps = 0.0;
  double tau_Nm = 0.0;
};

// Maps Eq. 3.46 onto the actuator command: the position and velocity loops run on the actuator
// (kp = K_qp, kd = K_qd, q_d, qd_d), everything else enters tau_ff, evaluated here with the
// latest measurement: tau_ff = F_qd qd + F_qdd qd_d + K_taup (tau_d - tau) + F_taud tau_d + F_const.
// kOk; kInvalidInput for non-finite input or negative kp/kd (out: zero gains, zero torque,
// q_d = measured q, a limp-but-defined command).
Status ServoCommand(const ServoGains& gains, const ServoTarget& target, const ServoMeasurement& meas,
                    hal::JointCommand* out);

// Eq. 4.1: qd_d <- alpha (qd_d + qdd_d dt) + (1 - alpha) qd, alpha = 0.95 in the thesis; the
// leak towards the measured rate keeps the integrated target from drifting away.
inline constexpr double kDesiredVelocityAlpha = 0.95;
class DesiredVelocityIntegrator {
 public:
  void Reset(double qd_radps) { qd_d_ = qd_radps; }
  // kOk; kInvalidInput for non-finite input or alpha outside [0, 1] (state unchanged).
  Status Step(double qdd_d_radps2, double qd_measured_radps, double dt_s, double alpha = kDesiredVelocityAlpha);
  double value() const { return qd_d_; }

 private:
  double qd_d_ = 0.0;
};

}  // namespace fw::joint
