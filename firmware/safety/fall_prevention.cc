// fall_prevention.cc: the corrected capture point against the support hull (thesis 4.3.4).
#include "firmware/safety/fall_prevention.h"

#include <cmath>

namespace fw::safety {

Status ValidateFallPreventionConfig(const FallPreventionConfig& c) {
  if (!std::isfinite(c.margin_m) || c.confirm_ticks < 1 || !std::isfinite(c.gravity_mps2) || !(c.gravity_mps2 > 0.0) ||
      !std::isfinite(c.min_lipm_height_m) || !(c.min_lipm_height_m > 0.0)) {
    return Status::kInvalidInput;
  }
  return Status::kOk;
}

Status FallPrevention::Configure(const FallPreventionConfig& config) {
  configured_ = false;
  const Status s = ValidateFallPreventionConfig(config);
  if (!Ok(s)) return s;
  config_ = config;
  configured_ = true;
  Reset();
  return Status::kOk;
}

void FallPrevention::Reset() {
  triggered_ = false;
  trigger_t_s_ = -1.0;
  near_run_ = 0;
  last_ = FallCheck{};
}

Status FallPrevention::Check(const FallInput& in, FallCheck* out) {
  *out = last_;
  out->triggered = triggered_;
  out->trigger_t_s = trigger_t_s_;
  if (!configured_) return out->status = Status::kNotReady;
  bool finite = std::isfinite(in.t_s) && in.com_m.allFinite() && in.com_vel_mps.allFinite() &&
                in.com_offset_m.allFinite() && std::isfinite(in.lipm_height_m);
  if (in.num_support_points < 0 || in.num_support_points > kMaxSupportPoints) finite = false;
  for (int i = 0; finite && i < in.num_support_points; ++i) finite = in.support_points[static_cast<std::size_t>(i)].allFinite();
  if (!finite) return out->status = Status::kInvalidInput;

  FallCheck c;
  c.status = Status::kOk;
  c.omega_per_s = std::sqrt(config_.gravity_mps2 / std::fmax(in.lipm_height_m, config_.min_lipm_height_m));
  c.capture_point_m = in.com_m.head<2>() + in.com_vel_mps.head<2>() / c.omega_per_s;
  c.corrected_capture_point_m = c.capture_point_m + in.com_offset_m;
  if (in.num_support_points > 0) {
    IgnoreStatus(ConvexHull(in.support_points.data(), in.num_support_points, &c.hull),
                 "on failure the hull is empty, which reads as outside the support");
  }
  c.ccp_distance_m = SignedDistance(c.hull, c.corrected_capture_point_m);
  c.near_fall = c.ccp_distance_m < config_.margin_m;
  near_run_ = c.near_fall ? near_run_ + 1 : 0;
  if (!triggered_ && near_run_ >= config_.confirm_ticks) {
    triggered_ = true;
    trigger_t_s_ = in.t_s;
  }
  c.triggered = triggered_;
  c.trigger_t_s = trigger_t_s_;
  last_ = c;
  *out = c;
  return Status::kOk;
}

}  // namespace fw::safety
