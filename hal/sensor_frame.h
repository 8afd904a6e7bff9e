// sensor_frame.h: everything the controller reads in one tick (plain data, filled by drivers/).
#pragma once

#include <array>
#include <cstdint>

#include "hal/robot_io_limits.h"
#include "hal/time.h"

namespace fw::hal {

// Freshness of one device's data in the current cycle. `valid` is false until the first good
// frame arrives; `stale` is true when no new frame arrived in the last bus cycle (the values
// are then the last good ones); `missed_cycles` counts consecutive cycles without a frame
// (saturates at 65535).
struct Freshness {
  bool valid = false;
  bool stale = true;
  std::uint16_t missed_cycles = 0;
};

// One actuated joint as its actuator reports it (already decoded and scaled).
struct JointMeasurement {
  double q_rad = 0.0;      // joint position, URDF sign convention
  double qd_radps = 0.0;   // joint velocity
  double tau_Nm = 0.0;     // joint torque the actuator reports (from its current)
  Freshness freshness;
};

// IMU on the pelvis. Orientation of the IMU frame in the world (z up), unit quaternion, scalar
// first; angular rate and specific force (acceleration minus gravity) in the IMU frame.
struct ImuMeasurement {
  std::array<double, 4> quat_wxyz{1.0, 0.0, 0.0, 0.0};
  std::array<double, 3> gyro_radps{};
  std::array<double, 3> accel_mps2{};
  Freshness freshness;
};

// Foot force/torque sensor: the wrench the environment exerts on the foot, expressed in the
// sole frame (origin at the sole centre, z normal to the sole pointing up, x forward).
struct WrenchMeasurement {
  std::array<double, 3> force_N{};
  std::array<double, 3> torque_Nm{};
  Freshness freshness;
};

// One tick of sensor data. joints[0..num_joints) follow the robot description's joint order.
struct SensorFrame {
  TimeNs t_ns = 0;
  std::uint16_t num_joints = 0;
  std::array<JointMeasurement, kMaxJoints> joints{};
  ImuMeasurement imu;
  std::array<WrenchMeasurement, kNumFeet> foot_wrench{};
};

}  // namespace fw::hal
