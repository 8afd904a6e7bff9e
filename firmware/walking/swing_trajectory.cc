// swing_trajectory.cc: quintic swing foot trajectory (see the header).
#include "firmware/walking/swing_trajectory.h"

#include <cmath>

namespace fw::walking {
namespace {

bool InUnit(double x) { return std::isfinite(x) && x >= 0.0 && x <= 1.0; }

// Rotation vector of a rotation matrix (angle in [0, pi]).
Vec3 LogRotation(const Mat3& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

Mat3 ExpRotation(const Vec3& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

}  // namespace

Status ValidateSwingShape(const SwingShape& s) {
  if (!InUnit(s.xy_start_fraction) || !InUnit(s.xy_end_fraction) || !(s.xy_start_fraction < s.xy_end_fraction) ||
      !std::isfinite(s.apex_fraction) || !(s.apex_fraction > 0.0) || !(s.apex_fraction < 1.0) ||
      !std::isfinite(s.clearance_m) || s.clearance_m < 0.0 || !std::isfinite(s.touchdown_velocity_mps) ||
      s.touchdown_velocity_mps > 0.0) {
    return Status::kInvalidInput;
  }
  return Status::kOk;
}

Status SwingTrajectory::Plan(const Vec3& p0, const Mat3& r0, const Vec3& p1, const Mat3& r1, double t0_s,
                             double duration_s, const SwingShape& shape) {
  if (!p0.allFinite() || !r0.allFinite() || !p1.allFinite() || !r1.allFinite() || !std::isfinite(t0_s) ||
      !std::isfinite(duration_s) || !(duration_s > 0.0) || !Ok(ValidateSwingShape(shape))) {
    return Status::kInvalidInput;
  }
  t0_s_ = t0_s;
  duration_s_ = duration_s;
  p0_ = p0;
  p1_ = p1;
  r0_ = r0;
  r1_ = r1;
  phi_ = LogRotation(r0.transpose() * r1);
  t_xy0_ = shape.xy_start_fraction * duration_s;
  t_xy1_ = shape.xy_end_fraction * duration_s;
  t_apex_ = shape.apex_fraction * duration_s;
  blend_ = Quintic(0.0, 0.0, 0.0, 1.0, 0.0, 0.0, t_xy1_ - t_xy0_);
  apex_z_ = std::fmax(p0.z(), p1.z()) + shape.clearance_m;
  // Shared apex acceleration: -6 h / T^2 of the shorter rise, h the smaller of the two height
  // changes (for a level step this is the rest-to-rest sextic bump's -24 h / T_swing^2 at T =
  // T_swing / 2; the test checks the height stays between the ends and the apex).
  const double t_down = duration_s - t_apex_;
  const double rise = std::fmin(apex_z_ - p0.z(), apex_z_ - p1.z());
  const double t_short = std::fmin(t_apex_, t_down);
  const double a_apex = -6.0 * rise / (t_short * t_short);
  up_ = Quintic(p0.z(), 0.0, 0.0, apex_z_, 0.0, a_apex, t_apex_);
  down_ = Quintic(apex_z_, 0.0, a_apex, p1.z(), shape.touchdown_velocity_mps, 0.0, t_down);
  t_up0_ = 0.0;
  replanned_ = false;
  t_re_ = 0.0;
  planned_ = true;
  return Status::kOk;
}

Status SwingTrajectory::Replan(double t_s, const wbc::FrameTarget& from, const Vec3& p1, double end_s,
                               const SwingShape& shape) {
  if (!planned_) return Status::kNotReady;
  const double t = t_s - t0_s_;  // swing time now
  if (!from.pos_m.allFinite() || !from.vel_mps.allFinite() || !from.acc_mps2.allFinite() || !p1.allFinite() ||
      !std::isfinite(t) || !std::isfinite(end_s) || !(t >= 0.0) || !(t < duration_s_) || !(end_s > t_s + 1e-3) ||
      !Ok(ValidateSwingShape(shape))) {
    return Status::kInvalidInput;
  }
  // The orientation fraction's state now, before anything changes.
  const QuinticSample b = blend_.At(t - t_xy0_);
  const double dur = end_s - t0_s_;
  // x, y and the fraction: from their state now (held at rest until the shape's xy start, for
  // the stairs shape), at rest by the later of the shape's xy end and that share of the time left.
  const double t_xs = std::fmax(t, shape.xy_start_fraction * dur);
  const double t_xe = std::fmax(shape.xy_end_fraction * dur, t_xs + shape.xy_end_fraction * (dur - t_xs));
  x_ = Quintic(from.pos_m.x(), from.vel_mps.x(), from.acc_mps2.x(), p1.x(), 0.0, 0.0, t_xe - t_xs);
  y_ = Quintic(from.pos_m.y(), from.vel_mps.y(), from.acc_mps2.y(), p1.y(), 0.0, 0.0, t_xe - t_xs);
  blend_ = Quintic(b.p, b.v, b.a, 1.0, 0.0, 0.0, t_xe - t_xs);
  t_xy0_ = t_xs;
  t_xy1_ = t_xe;
  // Height.
  apex_z_ = std::fmax(p0_.z(), p1.z()) + shape.clearance_m;
  const double t_apex_new = shape.apex_fraction * dur;
  constexpr double kApexLead_s = 0.01;  // nearer than this the foot goes straight to the descent
  if (t < t_apex_ && t_apex_new - t > kApexLead_s) {
    const double rise = std::fmin(apex_z_ - p0_.z(), apex_z_ - p1.z());
    const double t_short = std::fmin(t_apex_new, dur - t_apex_new);
    const double a_apex = -6.0 * rise / (t_short * t_short);
    up_ = Quintic(from.pos_m.z(), from.vel_mps.z(), from.acc_mps2.z(), apex_z_, 0.0, a_apex, t_apex_new - t);
    down_ = Quintic(apex_z_, 0.0, a_apex, p1.z(), shape.touchdown_velocity_mps, 0.0, dur - t_apex_new);
    t_up0_ = t;
    t_apex_ = t_apex_new;
  } else {
    down_ = Quintic(from.pos_m.z(), from.vel_mps.z(), from.acc_mps2.z(), p1.z(), shape.touchdown_velocity_mps, 0.0,
                    dur - t);
    t_apex_ = t;
  }
  p1_ = p1;
  duration_s_ = dur;
  t_re_ = t;
  replanned_ = true;
  return Status::kOk;
}

Status SwingTrajectory::Sample(double t_s, wbc::FrameTarget* out) const {
  if (!planned_) return Status::kNotReady;
  double t = t_s - t0_s_;
  if (!(t >= 0.0)) t = 0.0;
  if (t > duration_s_) t = duration_s_;
  if (replanned_ && t < t_re_) t = t_re_;
  const QuinticSample b = blend_.At(t - t_xy0_);
  if (replanned_) {
    const QuinticSample x = x_.At(t - t_xy0_), y = y_.At(t - t_xy0_);
    out->pos_m.head<2>() = Vec2(x.p, y.p);
    out->vel_mps.head<2>() = Vec2(x.v, y.v);
    out->acc_mps2.head<2>() = Vec2(x.a, y.a);
  } else {
    out->pos_m.head<2>() = p0_.head<2>() + b.p * (p1_.head<2>() - p0_.head<2>());
    out->vel_mps.head<2>() = b.v * (p1_.head<2>() - p0_.head<2>());
    out->acc_mps2.head<2>() = b.a * (p1_.head<2>() - p0_.head<2>());
  }
  QuinticSample z;
  if (t < t_apex_) {
    z = up_.At(t - t_up0_);
  } else if (t < duration_s_) {
    z = down_.At(t - t_apex_);
  } else {
    z.p = p1_.z();
  }
  out->pos_m.z() = z.p;
  out->vel_mps.z() = z.v;
  out->acc_mps2.z() = z.a;
  out->rot = r0_ * ExpRotation(b.p * phi_);
  out->angvel_radps = r0_ * (b.v * phi_);
  out->angacc_radps2 = r0_ * (b.a * phi_);
  return Status::kOk;
}

}  // namespace fw::walking
