// stepping_region.cc: box region bounds, projection and foot clamping.
#include "firmware/middle/stepping_region.h"

#include <algorithm>
#include <cmath>

namespace fw::middle {

void RegionBounds(const SteppingRegion& region, planner::FootSide stance_side, Vec2& lo, Vec2& hi) {
  lo(0) = region.forward_min_m;
  hi(0) = region.forward_max_m;
  if (stance_side == planner::FootSide::kLeft) {
    lo(1) = -region.lateral_max_m;
    hi(1) = -region.lateral_min_m;
  } else {
    lo(1) = region.lateral_min_m;
    hi(1) = region.lateral_max_m;
  }
}

Mat2 YawRotation(double yaw_rad) {
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  Mat2 r;
  r << c, -s, s, c;
  return r;
}

Vec2 ProjectIntoRegion(const SteppingRegion& region, const Vec2& stance_xy_m, double stance_yaw_rad,
                       planner::FootSide stance_side, const Vec2& p_xy_m) {
  Vec2 lo, hi;
  RegionBounds(region, stance_side, lo, hi);
  const Mat2 r = YawRotation(stance_yaw_rad);
  Vec2 q = r.transpose() * (p_xy_m - stance_xy_m);
  q = q.cwiseMax(lo).cwiseMin(hi);
  return stance_xy_m + r * q;
}

Vec2 ClampToFoot(const Vec2& cop_xy_m, const Vec2& foot_xy_m, double foot_yaw_rad,
                 const Vec2& half_size_m) {
  const Mat2 r = YawRotation(foot_yaw_rad);
  Vec2 q = r.transpose() * (cop_xy_m - foot_xy_m);
  q = q.cwiseMax(-half_size_m).cwiseMin(half_size_m);
  return foot_xy_m + r * q;
}

}  // namespace fw::middle
