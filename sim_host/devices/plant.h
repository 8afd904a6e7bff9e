// plant.h: what the simulated devices need from the physics behind them: a joint for an MIT
// actuator, the motion of the body an IMU sits on, the ground's wrench on a foot.
#pragma once

#include "firmware/core/types.h"

namespace fw::sim::devices {

// The joint behind one actuator. The actuator drives it once before every physics step with
// exactly one of DriveImplicit / DriveTorque; the owner of the plant then steps the physics.
class JointPlant {
 public:
  virtual ~JointPlant() = default;
  // Joint angle, rad (URDF sign), and rate, rad/s, of the present physics state.
  virtual double position_rad() const = 0;
  virtual double velocity_radps() const = 0;
  // For the next step: the actuator torque tau = gain (v_target - qd_end), |tau| <= max_Nm,
  // with qd_end the joint rate at the END of the step (backward Euler of the impedance law,
  // stable for any gains). gain in N m s/rad (> 0), v_target in rad/s.
  virtual void DriveImplicit(double v_target_radps, double gain_Nms, double max_Nm) = 0;
  // For the next step: an actuator torque fixed over the step, N m (0: no actuator torque).
  virtual void DriveTorque(double tau_Nm) = 0;
  // The actuator torque the last step applied, N m (after the step).
  virtual double applied_torque_Nm() const = 0;
};

// What an IMU measures, before its own filter, noise and bias.
struct ImuTruth {
  Quat orientation = Quat::Identity();      // IMU frame in the world (z up); need not be normalised
  Vec3 gyro_radps = Vec3::Zero();           // angular rate, IMU frame
  Vec3 specific_force_mps2 = Vec3::Zero();  // acceleration minus gravity, IMU frame (+g z at rest)
};

// The body an IMU sits on. BeginTick and AfterStep follow the device's calls (per tick, per
// physics step); Sample is called at the end of the tick.
class ImuSource {
 public:
  virtual ~ImuSource() = default;
  virtual void BeginTick() {}
  virtual void AfterStep() {}
  virtual ImuTruth Sample(double tick_dt_s) = 0;
};

// The wrench the ground exerts on a foot, in the sole frame (origin at the sole centre, x
// forward, z up out of the sole): N, N m.
struct SoleWrench {
  Vec3 force_N = Vec3::Zero();
  Vec3 torque_Nm = Vec3::Zero();
};

class FootWrenchSource {
 public:
  virtual ~FootWrenchSource() = default;
  virtual void BeginTick() {}
  virtual void AfterStep() {}
  virtual SoleWrench Sample() = 0;
};

}  // namespace fw::sim::devices
