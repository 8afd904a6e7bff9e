// device_models.h: wire-level models of the robot's devices: MIT actuators (decode command
// frames, apply the impedance law to the ODE joint, quantised encoder, reply frames), the
// pelvis IMU and the foot force/torque sensors (sample the plant, stream frames).
#pragma once

#include <cstdint>
#include <vector>

#include "drivers/mit_protocol.h"
#include "drivers/wiring.h"
#include "hal/can_frame.h"
#include "sim_host/ode_world.h"
#include "sim_host/rng.h"

namespace fw::sim {

struct ActuatorModelOptions {
  bool implicit_law = true;   // law evaluated with the joint velocity at the end of each step
  int latency_ticks = 0;      // 0 or 1
  double coulomb_Nm = 0.0;    // joint friction (implicit ODE row)
  double viscous_Nms = 0.0;   // joint viscous friction (explicit)
  int encoder_bits = 18;      // counts per revolution = 2^bits
};

// One MIT-protocol actuator on joint `joint` of the plant. Per tick:
//   Receive(frame) for every frame on its bus (takes those with its id), BeginTick(), then per
//   physics step BeforeStep()/AfterStep(), then Reply() (one reply per frame received).
// The law: tau = kp (q_d - q) + kd (qd_d - qd) + tau_ff, saturated at the URDF effort limit,
// q from the quantised encoder. Implicit (default): as an ODE motor row with the joint state at
// the END of the step (backward Euler: kd' = kd + h kp, target velocity (kp (q_d - q) + kd qd_d
// + tau_ff) / kd', CFM 1 / kd', FMax = effort limit), which is unconditionally stable for any
// gains; explicit: a torque from the state at the START of the step with the finite-difference
// encoder velocity. Not in motor mode: no torque. Reported: encoder position, finite-difference
// velocity over the tick, the torque applied in the last step.
class ActuatorModel {
 public:
  ActuatorModel(const drivers::DeviceWiring& wiring, const drivers::BusConfig& bus, std::uint16_t reply_id,
                int joint, double effort_limit, const ActuatorModelOptions& options);

  bool Receive(const hal::CanFrame& frame);
  void BeginTick(const OdeWorld& world);
  void BeforeStep(OdeWorld& world, double dt_s);
  void AfterStep(const OdeWorld& world, double dt_s);
  // Samples the encoder at the end of the tick and appends this tick's replies to *out.
  void Reply(const OdeWorld& world, double tick_dt_s, std::vector<hal::CanFrame>* out);
  void ConfigureFriction(OdeWorld& world) const;

  int joint() const { return joint_; }
  const drivers::DeviceWiring& wiring() const { return wiring_; }
  bool motor_on() const { return motor_on_; }
  double applied_torque_Nm() const { return tau_applied_; }
  const hal::JointCommand& active_command() const { return active_; }
  std::uint64_t frames_received() const { return frames_received_; }

 private:
  double Encoder(const OdeWorld& world) const;

  drivers::DeviceWiring wiring_;
  drivers::BusConfig bus_;
  std::uint16_t reply_id_;
  int joint_;
  double effort_;
  ActuatorModelOptions options_;
  double lsb_rad_;
  bool motor_on_ = false;
  bool pending_motor_on_ = false;
  double zero_offset_rad_ = 0.0;
  hal::JointCommand received_{};  // decoded this tick
  bool received_command_ = false;
  hal::JointCommand pending_{};   // for one-tick latency
  bool pending_valid_ = false;
  hal::JointCommand active_{};
  bool active_valid_ = false;
  int replies_due_ = 0;
  double q_at_last_reply_ = 0.0;
  double q_enc_prev_step_ = 0.0;
  bool have_prev_ = false;
  // Implicit law parameters of the current step (to report the torque afterwards).
  double kd_eff_ = 0.0, v_target_ = 0.0;
  bool implicit_step_ = false;
  double tau_applied_ = 0.0;
  std::uint64_t frames_received_ = 0;
};

// Noise figures of the sensor models at --sensor-noise 1 (MEMS-class IMU, strain-gauge F/T).
struct SensorNoise {
  double gyro_noise_radps = 2e-3, gyro_bias_radps = 1e-3;
  double accel_noise_mps2 = 2e-2, accel_bias_mps2 = 2e-2;
  double orientation_noise_rad = 1e-3;
  double force_noise_N = 1.0, torque_noise_Nm = 0.1;
  // Bandwidth of the IMU's internal first-order low-pass on rate and acceleration (MEMS IMUs
  // filter before output; it also tames the contact solver's step-to-step jitter), Hz.
  double imu_bandwidth_Hz = 100.0;
  SensorNoise Scaled(double s) const;
};

// IMU on `link` (its link frame is the IMU frame): orientation, body-frame rate and specific
// force (finite difference of the link origin velocity over the tick, minus gravity), through a
// first-order low-pass of noise.imu_bandwidth_Hz, plus white noise and a constant seeded bias.
class ImuModel {
 public:
  ImuModel(const drivers::DeviceWiring& wiring, const drivers::BusConfig& bus, int link, double gravity_mps2,
           const SensorNoise& noise, std::uint64_t seed);
  void BeginTick(const OdeWorld& world);
  hal::CanFrame Sample(const OdeWorld& world, double tick_dt_s, hal::TimeNs t_ns);

 private:
  drivers::DeviceWiring wiring_;
  drivers::BusConfig bus_;
  int link_;
  double gravity_;
  SensorNoise noise_;
  Rng rng_;
  Vec3 gyro_bias_, accel_bias_;
  Vec3 v_prev_ = Vec3::Zero();
  Vec3 gyro_filtered_ = Vec3::Zero(), accel_filtered_ = Vec3::Zero();
  bool filter_started_ = false;
  std::uint8_t sequence_ = 0;
};

// Foot F/T sensor: the contact wrench on the foot body averaged over the tick's physics steps,
// about the origin of `sole_link` and in its axes, with white noise.
class FootFtModel {
 public:
  FootFtModel(const drivers::DeviceWiring& wiring, const drivers::BusConfig& bus, int sole_link,
              const SensorNoise& noise, std::uint64_t seed);
  void BeginTick();
  void AfterStep(const OdeWorld& world);
  hal::CanFrame Sample(const OdeWorld& world, hal::TimeNs t_ns);
  // The last sample without noise (ground truth): sole frame, and the force in world axes.
  const Vec3& true_force_N() const { return force_sole_; }
  const Vec3& true_force_world_N() const { return force_world_; }
  const Vec3& true_torque_Nm() const { return torque_sole_; }
  int sole_link() const { return sole_link_; }

 private:
  drivers::DeviceWiring wiring_;
  drivers::BusConfig bus_;
  int sole_link_;
  SensorNoise noise_;
  Rng rng_;
  Vec3 force_sum_ = Vec3::Zero(), torque_sum_ = Vec3::Zero();  // world axes, about world origin
  int steps_ = 0;
  Vec3 force_sole_ = Vec3::Zero(), torque_sole_ = Vec3::Zero(), force_world_ = Vec3::Zero();
  std::uint8_t sequence_ = 0;
};

}  // namespace fw::sim
