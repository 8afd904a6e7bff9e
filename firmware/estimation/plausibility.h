// plausibility.h: bounds on finite sensor values a standing or walking humanoid can really
// produce, and the checks the state estimator applies to each sample before it uses it.
//
// A sample outside its bound is treated like a non-finite one (rejected, the last good value
// kept, flagged and counted in EstimatorHealth); see StateEstimator::Step.
#pragma once

#include "firmware/core/types.h"

namespace fw::estimation {

struct PlausibilityLimits {
  // A measured joint angle may exceed the URDF position limits by this much (hard stops give a
  // little; 0.3 rad is 17 degrees). Joints without limits (continuous) are not checked.
  double joint_limit_margin_rad = 0.3;
  // |qd| up to this multiple of the URDF velocity limit (back-driven joints in a fall can exceed
  // the motor's rated speed; 3x leaves room). Joints without a velocity limit are not checked.
  double joint_rate_factor = 3.0;
  // Pelvis angular rate bound, rad/s. A falling 1 m pendulum turns at about 3-5 rad/s; the IMU
  // frame clamps at 32.767 rad/s (drivers/imu_codec.h), so 25 rad/s is never a real reading.
  double imu_max_rate_radps = 25.0;
  // Specific force bound, m/s^2 (12 g; the IMU frame clamps at 131 m/s^2).
  double imu_max_accel_mps2 = 120.0;
  // |norm(q) - 1| the IMU quaternion may show (the driver renormalises; its parse check is 1 %).
  double imu_quat_norm_tolerance = 0.01;
  // Consecutive orientations may differ by the gyro's rotation over the elapsed time, times
  // imu_jump_rate_factor, plus this angle (quantisation 3e-5 and noise are far below it), rad.
  double imu_jump_tolerance_rad = 0.05;
  double imu_jump_rate_factor = 1.5;
};

// True when a finite joint sample lies inside the bounds; lower/upper/velocity_limit are the
// model's (infinite when the URDF gives none).
bool JointSamplePlausible(double q_rad, double qd_radps, double lower_rad, double upper_rad,
                          double velocity_limit_radps, const PlausibilityLimits& limits);

// True when a finite IMU sample's quaternion norm, rate and specific force lie inside the bounds.
bool ImuSamplePlausible(const Quat& q_raw, const Vec3& gyro_radps, const Vec3& accel_mps2,
                        const PlausibilityLimits& limits);

// True when the orientation `next` can follow `previous` (both unit) within elapsed_s given the
// gyro magnitudes at both ends: angle <= factor * max(|w0|, |w1|) * elapsed + tolerance.
bool OrientationStepPlausible(const Quat& previous, const Quat& next, double rate0_radps, double rate1_radps,
                              double elapsed_s, const PlausibilityLimits& limits);

}  // namespace fw::estimation
