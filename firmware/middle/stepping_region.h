// stepping_region.h: the box of allowed footholds relative to the stance foot (thesis 5.2.1,
// 6.1.1) and its geometry helpers.
#pragma once

#include "firmware/core/types.h"
#include "firmware/planner/footstep.h"

namespace fw::middle {

// Offsets of the next foothold from the stance foot, in the stance foot's frame (x forward along
// its yaw, y to its left) [m]. The lateral range is for the swing foot on the stance foot's
// outside: for a left stance foot the offset is in [-lateral_max, -lateral_min], for a right one
// in [lateral_min, lateral_max]. Defaults: thesis 5.2.1 (+-0.5 m forward, [0.17, 0.6] m lateral);
// 6.1.1 uses +-1 m forward.
struct SteppingRegion {
  double forward_min_m = -0.5;
  double forward_max_m = 0.5;
  double lateral_min_m = 0.17;
  double lateral_max_m = 0.6;
};

// Bounds of the offset in the stance frame for a stance foot on `side`: lo <= q <= hi.
void RegionBounds(const SteppingRegion& region, planner::FootSide stance_side, Vec2& lo, Vec2& hi);
// Rotation of a yaw angle (stance frame -> world) in the plane.
Mat2 YawRotation(double yaw_rad);
// The world point of the region closest to p (projection in the stance frame).
Vec2 ProjectIntoRegion(const SteppingRegion& region, const Vec2& stance_xy_m, double stance_yaw_rad,
                       planner::FootSide stance_side, const Vec2& p_xy_m);
// Clamps a CoP command into a foot rectangle of half sizes (along yaw, across) [m] around the
// foot centre (thesis 5.2.2: +-0.12 m by +-0.04 m).
Vec2 ClampToFoot(const Vec2& cop_xy_m, const Vec2& foot_xy_m, double foot_yaw_rad,
                 const Vec2& half_size_m);

}  // namespace fw::middle
