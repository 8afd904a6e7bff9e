// fall_detector.cc: the fall checks on the estimate.
#include "firmware/controller/fall_detector.h"

#include <algorithm>
#include <cmath>

namespace fw::controller {

const char* FallReasonName(FallReason reason) {
  switch (reason) {
    case FallReason::kNone: return "none";
    case FallReason::kTilt: return "tilt";
    case FallReason::kLowPelvis: return "low_pelvis";
    case FallReason::kSupportLost: return "support_lost";
    case FallReason::kCapturePoint: return "capture_point";
  }
  return "unknown";
}

Status FallDetector::Configure(const FallDetectorConfig& c, const wbc::IdParams& id_params) {
  configured_ = false;
  const double limits[] = {c.max_tilt_rad, c.min_height_ratio, c.max_capture_outside_m, c.gravity_mps2};
  for (double x : limits) {
    if (!std::isfinite(x) || x <= 0.0) return Status::kInvalidInput;
  }
  if (c.min_height_ratio >= 1.0 || c.max_unsupported_ticks <= 0 || c.confirm_ticks <= 0) return Status::kInvalidInput;
  config_ = c;
  id_params_ = id_params;
  configured_ = true;
  Reset();
  return Status::kOk;
}

void FallDetector::Reset() {
  reason_ = FallReason::kNone;
  reference_height_m_ = -1.0;
  tilt_run_ = low_run_ = support_run_ = capture_run_ = unsupported_ticks_ = 0;
  tilt_rad_ = height_m_ = capture_outside_m_ = 0.0;
}

bool FallDetector::Confirm(bool condition, int* run) const {
  *run = condition ? *run + 1 : 0;
  return *run >= config_.confirm_ticks;
}

FallReason FallDetector::Update(const estimation::EstimatorOutput& est, const RobotDynamics& dyn, bool support_planned) {
  if (!configured_ || !config_.enabled || reason_ != FallReason::kNone) return reason_;
  // Tilt: the angle between the pelvis z axis and the world z axis.
  const double cos_tilt = std::clamp(est.base_rot_world(2, 2), -1.0, 1.0);
  tilt_rad_ = std::acos(cos_tilt);
  // Height of the pelvis over the lower sole (kinematics in world axes: valid without contact).
  Vec2 lo = Vec2::Constant(1e9), hi = Vec2::Constant(-1e9);
  double sole_z = 1e9;
  for (std::size_t f = 0; f < est.sole_pos_world_m.size(); ++f) {
    const Vec3& p = est.sole_pos_world_m[f];
    const Mat3& r = est.sole_rot_world[f];
    sole_z = std::min(sole_z, p.z());
    const wbc::ContactParams& cp = id_params_.contacts[f];
    for (double x : {cp.x_min_m, cp.x_max_m}) {
      for (double y : {cp.y_min_m, cp.y_max_m}) {
        const Vec2 corner = (p + r * Vec3(x, y, 0.0)).head<2>();
        lo = lo.cwiseMin(corner);
        hi = hi.cwiseMax(corner);
      }
    }
  }
  height_m_ = est.base_pos_world_m.z() - sole_z;
  if (reference_height_m_ < 0.0 && std::isfinite(height_m_)) reference_height_m_ = height_m_;
  // Capture point of the LIPM at the CoM height over the lower sole.
  const Vec3 com = dyn.CoM();
  const Vec3 com_vel = est.com_offset.com_vel_fk_world_mps;
  const double z = std::max(0.2, com.z() - sole_z);
  const Vec2 xi = com.head<2>() + com_vel.head<2>() / std::sqrt(config_.gravity_mps2 / z);
  const Vec2 outside = (lo - xi).cwiseMax(xi - hi).cwiseMax(Vec2::Zero());
  capture_outside_m_ = outside.norm();
  unsupported_ticks_ = support_planned && est.contact == estimation::ContactState::kNone ? unsupported_ticks_ + 1 : 0;

  const bool finite = std::isfinite(tilt_rad_) && std::isfinite(height_m_) && std::isfinite(capture_outside_m_);
  if (Confirm(!finite || tilt_rad_ > config_.max_tilt_rad, &tilt_run_)) {
    reason_ = FallReason::kTilt;
  } else if (Confirm(height_m_ < config_.min_height_ratio * reference_height_m_, &low_run_)) {
    reason_ = FallReason::kLowPelvis;
  } else if (Confirm(unsupported_ticks_ > config_.max_unsupported_ticks, &support_run_)) {
    reason_ = FallReason::kSupportLost;
  } else if (Confirm(capture_outside_m_ > config_.max_capture_outside_m, &capture_run_)) {
    reason_ = FallReason::kCapturePoint;
  }
  return reason_;
}

}  // namespace fw::controller
