// so3_error.h: orientation error and the task-space PD law of thesis Eq. 3.19 for frames.
#pragma once

#include <cmath>

#include "firmware/core/types.h"

namespace fw::wbc {

// Rotation vector (world axes, rad) of R_desired R': the rotation that takes the current frame
// onto the desired one, angle in [0, pi]. Inputs are rotation matrices (axes in the world).
inline Vec3 RotationError(const Mat3& r_desired, const Mat3& r) {
  Quat q(Mat3(r_desired * r.transpose()));
  q.normalize();
  if (q.w() < 0.0) q.coeffs() *= -1.0;
  const Vec3 v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;
  return (2.0 * std::atan2(s, q.w()) / s) * v;
}

// Eq. 3.19 for an orientation: desired angular acceleration (world) with per-axis gains applied
// in the axes of the desired frame: R_d (Kp o R_d' e + Kd o R_d' (w_d - w)) + alpha_d.
inline Vec3 AngularPd(const Mat3& r_desired, const Mat3& r, const Vec3& w_desired, const Vec3& w,
                      const Vec3& alpha_desired, const Vec3& kp, const Vec3& kd) {
  const Vec3 e = r_desired.transpose() * RotationError(r_desired, r);
  const Vec3 ed = r_desired.transpose() * (w_desired - w);
  return r_desired * (kp.cwiseProduct(e) + kd.cwiseProduct(ed)) + alpha_desired;
}

// Eq. 3.19 for a position (world axes, per-axis gains).
inline Vec3 LinearPd(const Vec3& p_desired, const Vec3& p, const Vec3& v_desired, const Vec3& v,
                     const Vec3& a_desired, const Vec3& kp, const Vec3& kd) {
  return kp.cwiseProduct(p_desired - p) + kd.cwiseProduct(v_desired - v) + a_desired;
}

}  // namespace fw::wbc
