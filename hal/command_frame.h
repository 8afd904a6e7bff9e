// command_frame.h: everything the controller commands in one tick (plain data, sent by drivers/).
#pragma once

#include <array>
#include <cstdint>

#include "hal/robot_io_limits.h"

namespace fw::hal {

// One joint's impedance command: the actuator applies
//   tau = kp (q_d - q) + kd (qd_d - qd) + tau_ff,
// which is the thesis joint servo law (Eq. 1.1) with the gains on the actuator side.
struct JointCommand {
  double q_rad = 0.0;           // desired position q_d
  double qd_radps = 0.0;        // desired velocity qd_d
  double kp_Nm_per_rad = 0.0;   // position gain
  double kd_Nms_per_rad = 0.0;  // velocity gain
  double tau_ff_Nm = 0.0;       // feed-forward torque
};

// One tick of commands. joints[0..num_joints) follow the robot description's joint order.
// With motors_enabled false the drivers send every actuator the exit-motor-mode frame (the
// actuators go limp); when it turns true they send enter-motor-mode before the first command.
struct CommandFrame {
  bool motors_enabled = false;
  std::uint16_t num_joints = 0;
  std::array<JointCommand, kMaxJoints> joints{};
};

}  // namespace fw::hal
