// foot_pose.h: a foot's pose on the ground (sole centre and heading) and the planar frame
// arithmetic the footstep code works in (world frame z up, yaw about world z, radians).
#pragma once

#include <cmath>

#include "firmware/core/types.h"
#include "firmware/planner/footstep.h"

namespace fw::walking {

using planner::FootSide;

inline constexpr int SideIndex(FootSide s) { return s == FootSide::kLeft ? 0 : 1; }
inline constexpr FootSide OtherSide(FootSide s) { return s == FootSide::kLeft ? FootSide::kRight : FootSide::kLeft; }
// +1 for the left foot, -1 for the right (the sign of its lateral offset from the centre).
inline constexpr double LateralSign(FootSide s) { return s == FootSide::kLeft ? 1.0 : -1.0; }

// Sole centre in the world (m) and heading about world z (rad).
struct FootPose {
  Vec3 pos_m = Vec3::Zero();
  double yaw_rad = 0.0;
};

// Angle wrapped into (-pi, pi].
inline double WrapAngle(double a) {
  if (!std::isfinite(a)) return a;
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

inline Mat2 Rot2(double yaw_rad) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  Mat2 r;
  r << c, -s, s, c;
  return r;
}

// Pose of `p` expressed in the frame of `base` (x forward along base's heading, y left).
inline FootPose Relative(const FootPose& base, const FootPose& p) {
  FootPose r;
  r.pos_m.head<2>() = Rot2(base.yaw_rad).transpose() * (p.pos_m.head<2>() - base.pos_m.head<2>());
  r.pos_m.z() = p.pos_m.z() - base.pos_m.z();
  r.yaw_rad = WrapAngle(p.yaw_rad - base.yaw_rad);
  return r;
}

// The inverse of Relative: `rel` given in base's frame, back in the world.
inline FootPose Compose(const FootPose& base, const FootPose& rel) {
  FootPose r;
  r.pos_m.head<2>() = base.pos_m.head<2>() + Rot2(base.yaw_rad) * rel.pos_m.head<2>();
  r.pos_m.z() = base.pos_m.z() + rel.pos_m.z();
  r.yaw_rad = WrapAngle(base.yaw_rad + rel.yaw_rad);
  return r;
}

inline bool Finite(const FootPose& p) { return p.pos_m.allFinite() && std::isfinite(p.yaw_rad); }

// The sole's rotation for a level foot with this heading.
inline Mat3 YawRotation(double yaw_rad) { return Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()).toRotationMatrix(); }

// Heading of a rotation matrix's x axis projected on the ground.
inline double YawOf(const Mat3& r) { return std::atan2(r(1, 0), r(0, 0)); }

}  // namespace fw::walking
