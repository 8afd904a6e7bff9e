// force_servo.cc: the hand target moved along the surface normal to hold a normal force (4.3.3).
#include "firmware/manipulation/force_servo.h"

#include <cmath>

namespace fw::manipulation {

Status ValidateForceServoConfig(const ForceServoConfig& c) {
  for (double x : {c.gain_m_per_Ns, c.filter_tau_s, c.max_rate_mps, c.max_depth_m, c.dt_s}) {
    if (!std::isfinite(x) || !(x > 0.0)) return Status::kInvalidInput;
  }
  return Status::kOk;
}

Status ForceServo::Start(const ForceServoConfig& config, const Vec3& base_pos_m, const Vec3& normal,
                         double desired_force_N) {
  if (!Ok(ValidateForceServoConfig(config)) || !base_pos_m.allFinite() || !normal.allFinite() ||
      std::fabs(normal.norm() - 1.0) > 1e-6 || !std::isfinite(desired_force_N) || desired_force_N < 0.0) {
    return Status::kInvalidInput;
  }
  config_ = config;
  base_pos_ = base_pos_m;
  normal_ = normal;
  desired_N_ = desired_force_N;
  filtered_N_ = 0.0;
  depth_m_ = 0.0;
  active_ = true;
  return Status::kOk;
}

Status ForceServo::SetDesiredForce(double desired_force_N) {
  if (!std::isfinite(desired_force_N) || desired_force_N < 0.0) return Status::kInvalidInput;
  desired_N_ = desired_force_N;
  return Status::kOk;
}

Status ForceServo::Step(const Vec3& wrist_force_world_N, Vec3* target_pos_m) {
  Status s = Status::kOk;
  if (active_) {
    if (wrist_force_world_N.allFinite()) {
      const double fn = normal_.dot(wrist_force_world_N);
      const double a = 1.0 - std::exp(-config_.dt_s / config_.filter_tau_s);
      filtered_N_ += a * (fn - filtered_N_);
      double rate = config_.gain_m_per_Ns * (desired_N_ - filtered_N_);
      rate = std::fmax(-config_.max_rate_mps, std::fmin(config_.max_rate_mps, rate));
      depth_m_ = std::fmax(0.0, std::fmin(config_.max_depth_m, depth_m_ + rate * config_.dt_s));
    } else {
      s = Status::kInvalidInput;
    }
  }
  *target_pos_m = base_pos_ - depth_m_ * normal_;
  return s;
}

}  // namespace fw::manipulation
