// emulated_devices.h: wire-level actuator and sensor emulators for the vcan bench: MIT-protocol
// actuators with a one-joint motor-and-load model, a static IMU and foot force/torque sensors.
#pragma once

#include <cstdint>

#include "drivers/mit_protocol.h"
#include "drivers/wiring.h"
#include "hal/can_frame.h"

namespace fw::vcan_bench {

// The joint behind one actuator: J qdd = tau - b qd - tau_load, with tau the MIT impedance law
// tau = kp (q_d - q) + kd (qd_d - qd) + tau_ff saturated at the actuator's torque range. One
// command frame advances it by dt (the bench is driven by frames, not by a clock).
struct JointPlant {
  double inertia_kgm2 = 0.5;   // link inertia about the joint axis
  double viscous_Nms = 1.0;    // joint friction, N m s/rad
  double load_Nm = 0.0;        // constant load (gravity-like), N m
  double q0_rad = 0.0;         // position at power-up
};

// A plant sized for an actuator: inertia grows with the torque class (0.002 kg m^2 per N m of
// peak torque: 0.05 for 25 N m wrist motors, 1.8 for 900 N m leg joints), a load of 5 % of the
// peak torque, viscous friction of 0.2 % of peak torque per rad/s, start posture 0.05 rad.
JointPlant PlantForActuator(const drivers::MitRanges& ranges);

class EmulatedActuator {
 public:
  EmulatedActuator(const drivers::DeviceWiring& wiring, const drivers::BusConfig& bus, std::uint16_t reply_id,
                   const JointPlant& plant, double dt_s);

  // A frame addressed to this actuator (id == its CAN id): decodes it, applies the motor-mode
  // change or steps the joint with the commanded law. Returns true with *reply filled when the
  // actuator answers (every decodable frame, unless silenced).
  bool Handle(const hal::CanFrame& frame, hal::CanFrame* reply);
  void set_silenced(bool silenced) { silenced_ = silenced; }

  const drivers::DeviceWiring& wiring() const { return wiring_; }
  double q_rad() const { return q_rad_ - zero_rad_; }
  double qd_radps() const { return qd_radps_; }
  double tau_Nm() const { return tau_Nm_; }
  bool motor_on() const { return motor_on_; }
  bool silenced() const { return silenced_; }
  std::uint64_t frames() const { return frames_; }
  std::uint64_t replies() const { return replies_; }
  std::uint64_t bad_frames() const { return bad_frames_; }
  const hal::JointCommand& last_command() const { return last_; }
  // |q - q_d| after the last command with stiffness (kp > 0): how well the posture was held.
  double hold_error_rad() const { return hold_error_rad_; }
  drivers::MitFrameKind last_kind() const { return last_kind_; }

 private:
  void Step(const hal::JointCommand& cmd);

  drivers::DeviceWiring wiring_;
  drivers::BusConfig bus_;
  std::uint16_t reply_id_;
  JointPlant plant_;
  double dt_s_;
  double q_rad_;
  double qd_radps_ = 0.0;
  double tau_Nm_ = 0.0;
  double zero_rad_ = 0.0;
  bool motor_on_ = false;
  bool silenced_ = false;
  std::uint64_t frames_ = 0;
  std::uint64_t replies_ = 0;
  std::uint64_t bad_frames_ = 0;
  hal::JointCommand last_{};
  double hold_error_rad_ = 0.0;
  drivers::MitFrameKind last_kind_ = drivers::MitFrameKind::kExitMotorMode;
};

// The pelvis IMU of a robot standing still: identity orientation, zero rate, +g specific force.
class EmulatedImu {
 public:
  EmulatedImu(const drivers::DeviceWiring& wiring, const drivers::BusConfig& bus);
  hal::CanFrame Sample(std::uint16_t time_us);
  const drivers::DeviceWiring& wiring() const { return wiring_; }

 private:
  drivers::DeviceWiring wiring_;
  drivers::BusConfig bus_;
  std::uint8_t sequence_ = 0;
};

// A foot sensor carrying half of the robot's weight (force along +z of the sole frame).
class EmulatedFootFt {
 public:
  EmulatedFootFt(const drivers::DeviceWiring& wiring, const drivers::BusConfig& bus, double robot_mass_kg);
  hal::CanFrame Sample(std::uint16_t time_us);
  const drivers::DeviceWiring& wiring() const { return wiring_; }

 private:
  drivers::DeviceWiring wiring_;
  drivers::BusConfig bus_;
  double fz_N_;
  std::uint8_t sequence_ = 0;
};

}  // namespace fw::vcan_bench
