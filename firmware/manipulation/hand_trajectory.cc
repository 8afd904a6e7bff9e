// hand_trajectory.cc: quintic position splines and slerp orientation for one hand (thesis 4.3.1).
#include "firmware/manipulation/hand_trajectory.h"

#include <cmath>

namespace fw::manipulation {
namespace {

bool IsRotation(const Mat3& r) {
  return r.allFinite() && (r * r.transpose() - Mat3::Identity()).norm() < 1e-6 && r.determinant() > 0.0;
}

}  // namespace

void HandTrajectory::Hold(const Vec3& pos_m, const Mat3& rot) {
  for (int k = 0; k < 3; ++k) axis_[static_cast<std::size_t>(k)] = Quintic(pos_m[k], 0, 0, pos_m[k], 0, 0, 0.0);
  q_start_ = q_goal_ = Quat(rot).normalized();
  rot_angle_ = 0.0;
  blend_ = Quintic(1, 0, 0, 1, 0, 0, 0.0);
  t0_s_ = 0.0;
  duration_s_ = 0.0;
  goal_pos_ = pos_m;
  goal_rot_ = q_goal_.toRotationMatrix();
}

Status HandTrajectory::MoveTo(double t_s, const Vec3& pos_m, const Mat3& rot, double duration_s,
                              const HandMotionLimits& limits) {
  if (!std::isfinite(t_s) || !pos_m.allFinite() || !IsRotation(rot) || std::isnan(duration_s)) {
    return Status::kInvalidInput;
  }
  const HandSample now = Sample(t_s);
  const Quat q_now = Quat(now.rot).normalized();
  Quat q_goal = Quat(rot).normalized();
  if (q_now.dot(q_goal) < 0.0) q_goal.coeffs() *= -1.0;  // the short way round
  // Rotation from now to the goal in world axes: q_goal = q_rel * q_now.
  const Eigen::AngleAxisd rel(q_goal * q_now.conjugate());
  double angle = rel.angle();
  Vec3 axis = rel.axis();
  if (angle > M_PI) {
    angle = 2.0 * M_PI - angle;
    axis = -axis;
  }
  const double dist = (pos_m - now.pos_m).norm();
  double T = duration_s;
  if (!(T > 0.0)) {
    T = std::fmax(limits.min_duration_s, kQuinticPeakFactor * std::fmax(dist / limits.max_speed_mps,
                                                                         angle / limits.max_angular_speed_radps));
  }
  if (!std::isfinite(T)) return Status::kInvalidInput;
  for (int k = 0; k < 3; ++k) {
    axis_[static_cast<std::size_t>(k)] = Quintic(now.pos_m[k], now.vel_mps[k], now.acc_mps2[k], pos_m[k], 0.0, 0.0, T);
  }
  // Slerp fraction: its initial rate carries the current angular velocity along the new axis.
  const double s_rate0 = angle > 1e-9 ? std::fmax(0.0, now.angvel_radps.dot(axis) / angle) : 0.0;
  blend_ = Quintic(0.0, s_rate0, 0.0, 1.0, 0.0, 0.0, T);
  q_start_ = q_now;
  q_goal_ = q_goal;
  rot_axis_ = axis;
  rot_angle_ = angle;
  t0_s_ = t_s;
  duration_s_ = T;
  goal_pos_ = pos_m;
  goal_rot_ = q_goal.toRotationMatrix();
  return Status::kOk;
}

Status HandTrajectory::Nudge(double t_s, const Vec3& dp_m, const Vec3& drot_rad, const HandMotionLimits& limits) {
  if (!dp_m.allFinite() || !drot_rad.allFinite()) return Status::kInvalidInput;
  const double a = drot_rad.norm();
  const Mat3 dr = a > 0.0 ? Mat3(Eigen::AngleAxisd(a, drot_rad / a)) : Mat3::Identity();
  return MoveTo(t_s, goal_pos_ + dp_m, dr * goal_rot_, 0.0, limits);
}

HandSample HandTrajectory::Sample(double t_s) const {
  HandSample out;
  const double t = t_s - t0_s_;
  for (int k = 0; k < 3; ++k) {
    const QuinticSample q = axis_[static_cast<std::size_t>(k)].At(t);
    out.pos_m[k] = q.p;
    out.vel_mps[k] = q.v;
    out.acc_mps2[k] = q.a;
  }
  if (rot_angle_ > 0.0) {
    const QuinticSample s = blend_.At(t);
    // slerp(q_start, q_goal, s) = exp(s angle axis) q_start; angular velocity angle s' axis.
    out.rot = (Quat(Eigen::AngleAxisd(s.p * rot_angle_, rot_axis_)) * q_start_).toRotationMatrix();
    out.angvel_radps = (rot_angle_ * s.v) * rot_axis_;
  } else {
    out.rot = q_goal_.toRotationMatrix();
  }
  return out;
}

}  // namespace fw::manipulation
