// pelvis_kalman_filter.cc: gain design (Riccati at start-up) and the per-tick predict/update.
#include "firmware/estimation/pelvis_kalman_filter.h"

#include <cmath>

namespace fw::estimation {

Mat6 PelvisKalmanFilter::Transition(double dt_s) {
  Mat6 f = Mat6::Identity();
  f.block<3, 3>(0, 3) = dt_s * Mat3::Identity();
  return f;
}

Mat6 PelvisKalmanFilter::ProcessNoise(const PelvisFilterNoise& noise, double dt_s) {
  // White acceleration a ~ N(0, s_a^2) held over the tick: G = [dt^2/2; dt], Q = s_a^2 G G',
  // plus the position random walk s_p^2 dt on the position block.
  const double sa2 = noise.accel_mps2 * noise.accel_mps2;
  const double sp2 = noise.position_walk_m_per_sqrt_s * noise.position_walk_m_per_sqrt_s;
  const double dt2 = dt_s * dt_s;
  Mat6 q = Mat6::Zero();
  q.block<3, 3>(0, 0) = (sa2 * dt2 * dt2 / 4.0 + sp2 * dt_s) * Mat3::Identity();
  q.block<3, 3>(0, 3) = (sa2 * dt2 * dt_s / 2.0) * Mat3::Identity();
  q.block<3, 3>(3, 0) = q.block<3, 3>(0, 3);
  q.block<3, 3>(3, 3) = (sa2 * dt2) * Mat3::Identity();
  return q;
}

Status PelvisKalmanFilter::Design(const PelvisFilterNoise& noise, double dt_s) {
  designed_ = false;
  double_ = SteadyStateKalman<6, 12>{};
  single_ = SteadyStateKalman<6, 6>{};
  const double vals[] = {dt_s, noise.accel_mps2, noise.position_walk_m_per_sqrt_s,
                         noise.foot_position_m, noise.foot_velocity_mps};
  for (double v : vals) {
    if (!std::isfinite(v) || !(v > 0.0)) return Status::kInvalidInput;
  }
  const Mat6 f = Transition(dt_s);
  const Mat6 q = ProcessNoise(noise, dt_s);
  const double rp = noise.foot_position_m * noise.foot_position_m;
  const double rv = noise.foot_velocity_mps * noise.foot_velocity_mps;

  // Single support: z = [p; v], H = I (Eq. 3.5 for one foot).
  Mat6 r1 = Mat6::Zero();
  r1.diagonal() << rp, rp, rp, rv, rv, rv;
  Status s = DesignSteadyStateKalman<6, 6>(f, Mat6::Identity(), q, r1, kMaxRiccatiIterations,
                                           kGainTolerance, &single_);
  if (!Ok(s)) {
    single_ = SteadyStateKalman<6, 6>{};
    return s;
  }
  // Double support: z = [p_l; p_r; v_l; v_r].
  Mat<12, 6> h2 = Mat<12, 6>::Zero();
  h2.block<3, 3>(0, 0) = Mat3::Identity();
  h2.block<3, 3>(3, 0) = Mat3::Identity();
  h2.block<3, 3>(6, 3) = Mat3::Identity();
  h2.block<3, 3>(9, 3) = Mat3::Identity();
  Mat<12, 12> r2 = Mat<12, 12>::Zero();
  r2.diagonal() << rp, rp, rp, rp, rp, rp, rv, rv, rv, rv, rv, rv;
  s = DesignSteadyStateKalman<6, 12>(f, h2, q, r2, kMaxRiccatiIterations, kGainTolerance, &double_);
  if (!Ok(s)) {
    single_ = SteadyStateKalman<6, 6>{};
    double_ = SteadyStateKalman<6, 12>{};
    return s;
  }
  designed_ = true;
  return Status::kOk;
}

void PelvisKalmanFilter::Reset(const Vec3& p_world_m, const Vec3& v_world_mps) {
  x_ << p_world_m, v_world_mps;
}

void PelvisKalmanFilter::Predict(const Vec3& a_world_mps2, double dt_s) {
  // Eq. 3.1: p_k = p_{k-1} + v_{k-1} dt, v_k = v_{k-1} + a dt.
  x_.head<3>() += dt_s * x_.tail<3>();
  x_.tail<3>() += dt_s * a_world_mps2;
}

void PelvisKalmanFilter::Update(ContactState contact,
                                const std::array<Vec3, hal::kNumFeet>& pos_from_foot,
                                const std::array<Vec3, hal::kNumFeet>& vel_from_foot) {
  if (!designed_) return;
  const Vec3 p = position();
  const Vec3 v = velocity();
  if (contact == ContactState::kDouble) {
    Vec<12> innovation;
    innovation << pos_from_foot[0] - p, pos_from_foot[1] - p, vel_from_foot[0] - v, vel_from_foot[1] - v;
    x_ += double_.gain.lazyProduct(innovation);
  } else if (contact == ContactState::kLeft || contact == ContactState::kRight) {
    const std::size_t foot = contact == ContactState::kLeft ? hal::kLeftFoot : hal::kRightFoot;
    Vec6 innovation;
    innovation << pos_from_foot[foot] - p, vel_from_foot[foot] - v;
    x_ += single_.gain.lazyProduct(innovation);
  }
}

}  // namespace fw::estimation
