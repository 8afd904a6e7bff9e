// estimator_config.h: the state estimator's plain configuration and its defaults.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/robot/robot_constants.h"
#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/estimation/com_offset_estimator.h"
#include "firmware/estimation/contact_state.h"
#include "firmware/estimation/gyro_bias.h"
#include "firmware/estimation/pelvis_kalman_filter.h"
#include "firmware/estimation/frozen_sensor.h"
#include "firmware/estimation/plausibility.h"
#include "hal/robot_io_limits.h"

namespace fw::estimation {

struct EstimatorConfig {
  double dt_s = 0.001;            // nominal tick (the gains are designed for it), s
  double gravity_mps2 = robot::kGravity_mps2;     // magnitude; world gravity is (0, 0, -gravity)

  PelvisFilterNoise pelvis_noise;
  ContactThresholds contact;      // foot normal force hysteresis, N

  // IMU mounting on the pelvis: IMU axes in base axes and IMU origin in the base frame (m).
  // The simulated robot's IMU frame is the pelvis link frame (identity, zero).
  Mat3 imu_rot_in_base = Mat3::Identity();
  Vec3 imu_pos_in_base_m = Vec3::Zero();
  // The IMU counts as stale (kFlagImuStale, health invalid) after this many missed cycles.
  std::uint16_t imu_max_missed_cycles = 5;
  // A foot F/T sample older than this many missed cycles is not used (kFlagFootInvalid): the
  // drivers keep the last good sample of a silent sensor or one that reports invalid.
  std::uint16_t foot_max_missed_cycles = 5;
  // Bounds beyond which a finite sample is rejected (plausibility.h; joint bounds relative to the
  // model's URDF limits).
  PlausibilityLimits plausibility;
  // Stuck-sensor detection (frozen_sensor.h): repeats and the witnesses' thresholds.
  FrozenSensorLimits frozen_sensor;

  // Second-order Butterworth cut-off per joint (Hz), model joint order (thesis Table 3.5).
  std::array<double, hal::kMaxJoints> velocity_cutoff_Hz{};
  // Rates used for the leg-kinematics velocity measurement: false = the raw rates as reported
  // (no filter delay; the Kalman gain does the smoothing), true = the Butterworth-filtered ones.
  bool kinematics_use_filtered_rates = false;
  // Joint compliance K_e (rad per N m) of Eq. 3.56, q_c = q - K_e tau; zero = off.
  std::array<double, hal::kMaxJoints> joint_compliance_rad_per_Nm{};

  // CoM offset estimator (Eq. 3.43-3.44).
  ComOffsetNoise com_noise;
  double lipm_height_m = 0.85;    // CoM height the offset gain is designed for, m
  double com_offset_settle_s = 1.0;  // contact time before ComOffsetOutput::valid
  // Gyro bias, estimated while both feet are planted (gyro_bias.h; reported, not subtracted).
  GyroBiasConfig gyro_bias;

  // Start-up: the world origin is placed so that the midpoint of the two soles is at
  // (initial_soles_xy_m, initial_ground_z_m) in the first initialised tick, yaw from the IMU.
  Vec2 initial_soles_xy_m = Vec2::Zero();
  double initial_ground_z_m = 0.0;
};

// The defaults above with velocity_cutoff_Hz filled from Table 3.5 for fw::RobotModel's joints.
// kCapacityExceeded when the model has more than hal::kMaxJoints joints.
Status MakeDefaultEstimatorConfig(EstimatorConfig* config);

}  // namespace fw::estimation
