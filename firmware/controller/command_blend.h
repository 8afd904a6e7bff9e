// command_blend.h: exact blend of two joint impedance commands (hand-over between controllers).
#pragma once

#include "hal/command_frame.h"

namespace fw::controller {

// out = a command whose actuator law tau = kp (q_d - q) + kd (qd_d - qd) + tau_ff equals
// (1 - beta) times a's law plus beta times b's for every q, qd (the law is affine in kp, kp q_d,
// kd, kd qd_d, tau_ff). beta is clamped to [0, 1]; joints beyond min(a, b).num_joints are not
// written; motors are enabled when either is.
inline void BlendCommands(const hal::CommandFrame& a, const hal::CommandFrame& b, double beta,
                          hal::CommandFrame* out) {
  beta = beta < 0.0 ? 0.0 : (beta > 1.0 ? 1.0 : beta);
  const double alpha = 1.0 - beta;
  out->motors_enabled = a.motors_enabled || b.motors_enabled;
  out->num_joints = a.num_joints < b.num_joints ? a.num_joints : b.num_joints;
  for (std::size_t i = 0; i < out->num_joints; ++i) {
    const hal::JointCommand& ca = a.joints[i];
    const hal::JointCommand& cb = b.joints[i];
    hal::JointCommand c;
    c.kp_Nm_per_rad = alpha * ca.kp_Nm_per_rad + beta * cb.kp_Nm_per_rad;
    c.kd_Nms_per_rad = alpha * ca.kd_Nms_per_rad + beta * cb.kd_Nms_per_rad;
    const double kq = alpha * ca.kp_Nm_per_rad * ca.q_rad + beta * cb.kp_Nm_per_rad * cb.q_rad;
    const double kv = alpha * ca.kd_Nms_per_rad * ca.qd_radps + beta * cb.kd_Nms_per_rad * cb.qd_radps;
    c.q_rad = c.kp_Nm_per_rad > 0.0 ? kq / c.kp_Nm_per_rad : alpha * ca.q_rad + beta * cb.q_rad;
    c.qd_radps = c.kd_Nms_per_rad > 0.0 ? kv / c.kd_Nms_per_rad : alpha * ca.qd_radps + beta * cb.qd_radps;
    c.tau_ff_Nm = alpha * ca.tau_ff_Nm + beta * cb.tau_ff_Nm;
    out->joints[i] = c;
  }
}

}  // namespace fw::controller
