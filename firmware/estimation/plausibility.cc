// plausibility.cc: the sensor plausibility checks of the state estimator.
#include "firmware/estimation/plausibility.h"

#include <algorithm>
#include <cmath>

namespace fw::estimation {

bool JointSamplePlausible(double q_rad, double qd_radps, double lower_rad, double upper_rad,
                          double velocity_limit_radps, const PlausibilityLimits& limits) {
  if (std::isfinite(lower_rad) && q_rad < lower_rad - limits.joint_limit_margin_rad) return false;
  if (std::isfinite(upper_rad) && q_rad > upper_rad + limits.joint_limit_margin_rad) return false;
  if (std::isfinite(velocity_limit_radps) && std::abs(qd_radps) > limits.joint_rate_factor * velocity_limit_radps) {
    return false;
  }
  return true;
}

bool ImuSamplePlausible(const Quat& q_raw, const Vec3& gyro_radps, const Vec3& accel_mps2,
                        const PlausibilityLimits& limits) {
  return std::abs(q_raw.norm() - 1.0) <= limits.imu_quat_norm_tolerance &&
         gyro_radps.norm() <= limits.imu_max_rate_radps && accel_mps2.norm() <= limits.imu_max_accel_mps2;
}

bool OrientationStepPlausible(const Quat& previous, const Quat& next, double rate0_radps, double rate1_radps,
                              double elapsed_s, const PlausibilityLimits& limits) {
  // Angle of the relative rotation, in [0, pi] (q and -q are the same rotation).
  const double dot = std::min(1.0, std::abs(previous.dot(next)));
  const double angle = 2.0 * std::acos(dot);
  const double rate = std::max(std::abs(rate0_radps), std::abs(rate1_radps));
  return angle <= limits.imu_jump_rate_factor * rate * std::max(0.0, elapsed_s) + limits.imu_jump_tolerance_rad;
}

}  // namespace fw::estimation
