// gyro_bias.cc: the gyro bias from windows of planted stance (leg kinematics as the reference).
#include "firmware/estimation/gyro_bias.h"

#include <cmath>

namespace fw::estimation {
namespace {

// The rotation vector (axis * angle) of a rotation matrix.
Vec3 Log(const Mat3& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

}  // namespace

Status GyroBiasEstimator::Configure(const GyroBiasConfig& c) {
  configured_ = false;
  for (double x : {c.settle_s, c.min_window_s, c.max_gyro_radps, c.max_joint_rate_radps, c.max_window_rotation_rad}) {
    if (!std::isfinite(x) || x < 0.0) return Status::kInvalidInput;
  }
  if (!(c.min_window_s > 0.0) || !(c.max_window_rotation_rad > 0.0)) return Status::kInvalidInput;
  config_ = c;
  configured_ = true;
  Reset();
  return Status::kOk;
}

void GyroBiasEstimator::Reset() {
  planted_s_ = 0.0;
  gyro_sum_rad_.setZero();
  out_ = GyroBiasOutput{};
}

void GyroBiasEstimator::Update(const Vec3& gyro, const std::array<Mat3, hal::kNumFeet>& sole_rot, bool both_feet,
                               double max_joint_rate, double dt_s, const Mat3& imu_rot_in_base) {
  if (!configured_) return;
  bool finite = gyro.allFinite() && std::isfinite(max_joint_rate) && std::isfinite(dt_s) && dt_s > 0.0;
  for (const Mat3& r : sole_rot) finite = finite && r.allFinite();
  const bool slow = finite && both_feet && gyro.norm() <= config_.max_gyro_radps &&
                    max_joint_rate <= config_.max_joint_rate_radps;
  if (!slow) {
    planted_s_ = 0.0;
    out_.still = false;  // the estimate is held
    return;
  }
  planted_s_ += dt_s;
  if (planted_s_ < config_.settle_s) return;
  if (!out_.still) {  // a new window starts here
    sole_rot_start_ = sole_rot;
    gyro_sum_rad_.setZero();
    out_.window_s = 0.0;
    out_.still = true;
    ++out_.windows;
    return;
  }
  gyro_sum_rad_ += gyro * dt_s;
  out_.window_s += dt_s;
  Vec3 kin = Vec3::Zero();
  for (std::size_t f = 0; f < sole_rot.size(); ++f) kin += Log(sole_rot_start_[f] * sole_rot[f].transpose());
  kin /= static_cast<double>(sole_rot.size());
  if (kin.norm() > config_.max_window_rotation_rad) {  // a foot turned or slipped: start again
    out_.still = false;
    planted_s_ = 0.0;
    return;
  }
  if (out_.window_s >= config_.min_window_s) {
    out_.bias_base_radps = (gyro_sum_rad_ - kin) / out_.window_s;
    out_.bias_imu_radps = imu_rot_in_base.transpose() * out_.bias_base_radps;
    out_.valid = true;
  }
}

}  // namespace fw::estimation
