// swing_blend.cc: Eq. 5.4.
#include "firmware/middle/swing_blend.h"

#include <cmath>

namespace fw::middle {

double SwingBlendAlpha(double t_s, double liftoff_s, double swing_duration_s) {
  if (!std::isfinite(t_s) || !std::isfinite(liftoff_s) || !std::isfinite(swing_duration_s) ||
      !(swing_duration_s > 0.0)) {
    return 1.0;
  }
  if (t_s >= liftoff_s + swing_duration_s) return 1.0;
  const double a = (t_s - liftoff_s) / swing_duration_s;
  return a < 0.0 ? 0.0 : a;
}

Vec3 SwingTargetAcceleration(const SwingBlendInput& in) {
  const double alpha = SwingBlendAlpha(in.t_s, in.liftoff_s, in.swing_duration_s);
  const Vec3 target = in.x_des_m + alpha * (in.optimised_m - in.planned_m);
  return in.kp_per_s2 * (target - in.x_m) + in.kd_per_s * (in.xd_des_mps - in.xd_mps) +
         in.xdd_des_mps2;
}

}  // namespace fw::middle
