// configuration.h: floating-base configuration space of a generated model (neutral q, integration).
//
// q = [base position (3, m, world), base quaternion (w, x, y, z), joints], v = [base linear
// velocity (base axes), base angular velocity (base axes), joint rates]: see the conventions at the
// top of every generated robot header.
#pragma once

#include <cmath>

#include "hal/status.h"
#include "firmware/core/types.h"

namespace fw::model {

// Quaternion (w, x, y, z) stored at q[3..6] as an Eigen quaternion (not normalised).
template <class Derived>
Quat BaseQuaternion(const Eigen::MatrixBase<Derived>& q) {
  return Quat(q(3), q(4), q(5), q(6));
}

// The neutral configuration: base at the world origin, identity orientation, joints at zero.
template <class Model>
Vec<Model::kNq> NeutralConfiguration() {
  Vec<Model::kNq> q = Vec<Model::kNq>::Zero();
  q(3) = 1.0;
  return q;
}

// Rotation exp([w]x) for a rotation vector w (rad), exact for small and large angles.
inline Mat3 ExpSo3(const Vec3& w) {
  const double theta2 = w.squaredNorm();
  const double theta = std::sqrt(theta2);
  // a = sin(t)/t, b = (1 - cos(t))/t^2; Taylor series below 1e-4 rad (error < 1e-17).
  const double a = theta < 1e-4 ? 1.0 - theta2 / 6.0 : std::sin(theta) / theta;
  const double b = theta < 1e-4 ? 0.5 - theta2 / 24.0 : (1.0 - std::cos(theta)) / theta2;
  const Mat3 k = Skew(w);
  return Mat3::Identity() + a * k + b * (k * k);
}

// q_out = q advanced by v for dt_s seconds: the base by the SE(3) exponential of its body twist
// (constant body-frame velocity), joints linearly. The output quaternion is normalised.
// Returns kInvalidInput (and q_out = q) for non-finite input or a zero quaternion.
template <class Model>
Status Integrate(const Vec<Model::kNq>& q, const Vec<Model::kNv>& v, double dt_s,
                 Vec<Model::kNq>* q_out) {
  *q_out = q;
  const double qn = BaseQuaternion(q).norm();
  if (!q.allFinite() || !v.allFinite() || !std::isfinite(dt_s) || !(qn > 0.0)) {
    return Status::kInvalidInput;
  }
  const Quat quat = BaseQuaternion(q).normalized();
  const Mat3 rot = quat.toRotationMatrix();
  const Vec3 lin = v.template head<3>() * dt_s;
  const Vec3 ang = v.template segment<3>(3) * dt_s;
  // SE(3) exponential: p += R V(ang) lin, V = 1 + b [ang]x + c [ang]x^2.
  const double theta2 = ang.squaredNorm();
  const double theta = std::sqrt(theta2);
  const double b = theta < 1e-4 ? 0.5 - theta2 / 24.0 : (1.0 - std::cos(theta)) / theta2;
  const double c = theta < 1e-4 ? 1.0 / 6.0 - theta2 / 120.0 : (theta - std::sin(theta)) / (theta2 * theta);
  const Mat3 k = Skew(ang);
  const Mat3 left_jac = Mat3::Identity() + b * k + c * (k * k);
  q_out->template head<3>() = q.template head<3>() + rot * (left_jac * lin);
  Quat inc;
  if (theta < 1e-8) {
    inc = Quat(1.0, 0.5 * ang.x(), 0.5 * ang.y(), 0.5 * ang.z());
  } else {
    inc = Quat(Eigen::AngleAxisd(theta, ang / theta));
  }
  const Quat next = (quat * inc).normalized();
  (*q_out)(3) = next.w();
  (*q_out)(4) = next.x();
  (*q_out)(5) = next.y();
  (*q_out)(6) = next.z();
  q_out->template tail<Model::kNumJoints>() =
      q.template tail<Model::kNumJoints>() + dt_s * v.template tail<Model::kNumJoints>();
  return Status::kOk;
}

}  // namespace fw::model
