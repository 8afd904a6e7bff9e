// gyro_bias.h: the IMU gyro bias, estimated while the robot stands with both feet planted and held
// while it moves (reported in EstimatorOutput::gyro_bias; the estimator does not subtract it).
//
// With both soles fixed on the ground the pelvis rotation over a window [t0, t] is known from
// the leg kinematics alone: R_pelvis(t0)' R_pelvis(t) = R_sb(t0) R_sb(t)' with R_sb the sole's
// orientation in base axes (joint angles only), so whatever the robot sways
//   bias_base = (sum over the window of gyro_base dt - log(R_sb(t0) R_sb(t)')) / (t - t0),
// averaged over the two soles (small-angle: the sway stays far below the 0.1 rad that restarts
// the window). Joint-angle quantisation enters as error / window length (16-bit MIT position
// field, 3.8e-4 rad: ~1e-4 rad/s after 5 s). A window starts after both feet have been in
// contact with rates below the stillness limits for settle_s; any tick outside those conditions
// ends it (the estimate is held). valid once a window has lasted min_window_s. Fixed size, no loops.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/core/types.h"
#include "hal/robot_io_limits.h"
#include "hal/status.h"

namespace fw::estimation {

struct GyroBiasConfig {
  double settle_s = 0.5;            // planted and slow this long before a window starts
  double min_window_s = 2.0;        // window length before the first estimate is valid
  double max_gyro_radps = 0.3;      // |gyro| above this is motion (walking, pushes), not sway
  double max_joint_rate_radps = 0.5;  // any |joint rate| above this: moving
  double max_window_rotation_rad = 0.1;  // kinematic rotation beyond this restarts the window (slip)
};

struct GyroBiasOutput {
  Vec3 bias_base_radps = Vec3::Zero();  // pelvis (base) axes
  Vec3 bias_imu_radps = Vec3::Zero();   // IMU axes: the offset of the gyro's reading
  bool valid = false;                   // a window has lasted min_window_s (since Reset)
  bool still = false;                   // a window is running this tick
  double window_s = 0.0;                // the running (or last) window's length
  std::uint32_t windows = 0;            // windows started since Reset
};

class GyroBiasEstimator {
 public:
  // kInvalidInput for non-finite or non-positive limits; resets on success.
  Status Configure(const GyroBiasConfig& config);
  void Reset();
  // One tick: gyro in base axes (rad/s), the soles' orientations in base axes from the joint
  // angles, both feet in contact, the largest |joint rate|, the tick (s), the IMU axes in base
  // axes (for bias_imu). Non-finite inputs end the window (nothing is accumulated).
  void Update(const Vec3& gyro_base_radps, const std::array<Mat3, hal::kNumFeet>& sole_rot_in_base, bool both_feet,
              double max_joint_rate_radps, double dt_s, const Mat3& imu_rot_in_base);
  const GyroBiasOutput& output() const { return out_; }

 private:
  GyroBiasConfig config_;
  bool configured_ = false;
  double planted_s_ = 0.0;
  std::array<Mat3, hal::kNumFeet> sole_rot_start_{{Mat3::Identity(), Mat3::Identity()}};
  Vec3 gyro_sum_rad_ = Vec3::Zero();
  GyroBiasOutput out_;
};

}  // namespace fw::estimation
