// com_offset_estimator.cc: LIPM offset filter design and per-tick step (thesis Eq. 3.43-3.44).
#include "firmware/estimation/com_offset_estimator.h"

#include <cmath>

namespace fw::estimation {

Mat3 ComOffsetEstimator::Transition(double omega2, double dt_s) {
  Mat3 f = Mat3::Identity();
  f(0, 1) = dt_s;
  f(1, 0) = omega2 * dt_s;
  return f;
}

Status ComOffsetEstimator::Design(const ComOffsetNoise& noise, double lipm_height_m, double gravity_mps2,
                                  double dt_s) {
  designed_ = false;
  kf_ = SteadyStateKalman<3, 2>{};
  const double vals[] = {lipm_height_m, gravity_mps2, dt_s, noise.com_walk_m_per_sqrt_s,
                         noise.com_vel_walk_mps_per_sqrt_s, noise.offset_walk_m_per_sqrt_s,
                         noise.com_fk_m, noise.com_vel_fk_mps};
  for (double v : vals) {
    if (!std::isfinite(v) || !(v > 0.0)) return Status::kInvalidInput;
  }
  omega2_ = gravity_mps2 / lipm_height_m;
  const Mat3 f = Transition(omega2_, dt_s);
  Mat<2, 3> h;
  h << 1.0, 0.0, -1.0,
       0.0, 1.0, 0.0;
  Mat3 q = Mat3::Zero();
  q.diagonal() << noise.com_walk_m_per_sqrt_s * noise.com_walk_m_per_sqrt_s * dt_s,
      noise.com_vel_walk_mps_per_sqrt_s * noise.com_vel_walk_mps_per_sqrt_s * dt_s,
      noise.offset_walk_m_per_sqrt_s * noise.offset_walk_m_per_sqrt_s * dt_s;
  Mat2 r = Mat2::Zero();
  r.diagonal() << noise.com_fk_m * noise.com_fk_m, noise.com_vel_fk_mps * noise.com_vel_fk_mps;
  const Status s = DesignSteadyStateKalman<3, 2>(f, h, q, r, kMaxRiccatiIterations, kRiccatiTolerance, &kf_);
  if (!Ok(s)) {
    kf_ = SteadyStateKalman<3, 2>{};
    return s;
  }
  designed_ = true;
  return Status::kOk;
}

void ComOffsetEstimator::Reset(const Vec2& com_fk_m, const Vec2& com_vel_fk_mps) {
  x_ = Vec3(com_fk_m.x(), com_vel_fk_mps.x(), 0.0);
  y_ = Vec3(com_fk_m.y(), com_vel_fk_mps.y(), 0.0);
}

void ComOffsetEstimator::StepAxis(Vec3* s, double cop, double c_fk, double cd_fk, double dt_s) const {
  // LIPM prediction: cddot = w^2 (c - p_cop).
  const double c = (*s)(0), cd = (*s)(1);
  (*s)(0) = c + cd * dt_s;
  (*s)(1) = cd + omega2_ * (c - cop) * dt_s;
  // Update with y = [c_fk; cd_fk], predicted [c - e; cd].
  const Vec2 innovation(c_fk - ((*s)(0) - (*s)(2)), cd_fk - (*s)(1));
  *s += kf_.gain * innovation;
}

void ComOffsetEstimator::Step(const Vec2& cop_m, const Vec2& com_fk_m, const Vec2& com_vel_fk_mps, double dt_s) {
  if (!designed_) return;
  StepAxis(&x_, cop_m.x(), com_fk_m.x(), com_vel_fk_mps.x(), dt_s);
  StepAxis(&y_, cop_m.y(), com_fk_m.y(), com_vel_fk_mps.y(), dt_s);
}

void ComOffsetEstimator::Hold(const Vec2& com_fk_m, const Vec2& com_vel_fk_mps) {
  x_(0) = com_fk_m.x() + x_(2);
  x_(1) = com_vel_fk_mps.x();
  y_(0) = com_fk_m.y() + y_(2);
  y_(1) = com_vel_fk_mps.y();
}

}  // namespace fw::estimation
