// force_servo.h: hand force servoing of thesis 4.3.3: the arms are position controlled, so a
// desired normal force against a surface is obtained by moving the hand's kinematic target
// along the surface normal, driven by the wrist force/torque measurement.
//
// Law (an integral admittance): F_n = n . f_wrist is the normal force the hand exerts on the
// surface (f_wrist: the force the environment exerts on the hand, world axes; n: the surface
// normal, unit, world, pointing out of the surface towards the robot). Filtered by a first-order
// low-pass (time constant filter_tau_s), it moves the target offset d (m, along -n, into the
// surface): d_dot = gain (F_d - F_n), clamped to |d_dot| <= max_rate_mps and 0 <= d <= max_depth_m.
// The hand target is base_pos - d n. With the arm's stiffness k (N/m) the force error decays
// with the rate gain * k; the gain default (1.5e-3 m/(N s)) was chosen in the ODE simulation.
#pragma once

#include "hal/status.h"
#include "firmware/core/types.h"

namespace fw::manipulation {

struct ForceServoConfig {
  double gain_m_per_Ns = 1.5e-3;
  double filter_tau_s = 0.02;
  double max_rate_mps = 0.05;
  double max_depth_m = 0.15;
  double dt_s = 1e-3;
};

// kOk when every value is finite and positive; kInvalidInput otherwise.
Status ValidateForceServoConfig(const ForceServoConfig& config);

class ForceServo {
 public:
  // Starts pressing at desired_force_N (>= 0) along -normal from base_pos_m. kInvalidInput for
  // a bad configuration, a non-finite or negative force, or a normal that is not unit length.
  Status Start(const ForceServoConfig& config, const Vec3& base_pos_m, const Vec3& normal, double desired_force_N);
  void Stop() { active_ = false; }
  bool active() const { return active_; }
  // One tick with the measured wrist force (environment on the hand, world, N). Returns the
  // hand target position. kInvalidInput for a non-finite measurement: the offset is held.
  Status Step(const Vec3& wrist_force_world_N, Vec3* target_pos_m);

  double normal_force_N() const { return filtered_N_; }  // filtered F_n
  double depth_m() const { return depth_m_; }
  double desired_force_N() const { return desired_N_; }
  const Vec3& normal() const { return normal_; }
  const Vec3& base_pos() const { return base_pos_; }
  // Sets the desired force without restarting (e.g. a ramp); kInvalidInput for a bad value.
  Status SetDesiredForce(double desired_force_N);

 private:
  ForceServoConfig config_;
  bool active_ = false;
  Vec3 base_pos_ = Vec3::Zero();
  Vec3 normal_ = Vec3::UnitX();
  double desired_N_ = 0.0;
  double filtered_N_ = 0.0;
  double depth_m_ = 0.0;
};

}  // namespace fw::manipulation
