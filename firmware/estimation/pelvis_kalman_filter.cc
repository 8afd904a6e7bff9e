// pelvis_kalman_filter.cc: gain design (Riccati at start-up) and the per-tick predict/update.
#include "firmware/estimation/pelvis_kalman_filter.h"

#include <cmath>

namespace fw::estimation {

using Mat9 = Mat<PelvisKalmanFilter::kN, PelvisKalmanFilter::kN>;

Mat9 PelvisKalmanFilter::Transition(double dt_s) {
  Mat9 f = Mat9::Identity();
  f.block<3, 3>(0, 3) = dt_s * Mat3::Identity();
  f.block<3, 3>(3, 6) = -dt_s * Mat3::Identity();
  return f;
}

Mat9 PelvisKalmanFilter::ProcessNoise(const PelvisFilterNoise& noise, double dt_s) {
  // White acceleration a ~ N(0, s_a^2) held over the tick: G = [dt^2/2; dt], Q = s_a^2 G G',
  // plus the position random walk s_p^2 dt and the bias random walk s_b^2 dt.
  const double sa2 = noise.accel_mps2 * noise.accel_mps2;
  const double sp2 = noise.position_walk_m_per_sqrt_s * noise.position_walk_m_per_sqrt_s;
  const double sb2 = noise.accel_bias_walk_mps2_per_sqrt_s * noise.accel_bias_walk_mps2_per_sqrt_s;
  const double dt2 = dt_s * dt_s;
  Mat9 q = Mat9::Zero();
  q.block<3, 3>(0, 0) = (sa2 * dt2 * dt2 / 4.0 + sp2 * dt_s) * Mat3::Identity();
  q.block<3, 3>(0, 3) = (sa2 * dt2 * dt_s / 2.0) * Mat3::Identity();
  q.block<3, 3>(3, 0) = q.block<3, 3>(0, 3);
  q.block<3, 3>(3, 3) = (sa2 * dt2) * Mat3::Identity();
  q.block<3, 3>(6, 6) = (sb2 * dt_s) * Mat3::Identity();
  return q;
}

Mat<12, PelvisKalmanFilter::kN> PelvisKalmanFilter::DoubleSupportH() {
  Mat<12, kN> h = Mat<12, kN>::Zero();
  h.block<3, 3>(0, 0) = Mat3::Identity();
  h.block<3, 3>(3, 0) = Mat3::Identity();
  h.block<3, 3>(6, 3) = Mat3::Identity();
  h.block<3, 3>(9, 3) = Mat3::Identity();
  return h;
}

Mat<6, PelvisKalmanFilter::kN> PelvisKalmanFilter::SingleSupportH() {
  Mat<6, kN> h = Mat<6, kN>::Zero();
  h.block<3, 3>(0, 0) = Mat3::Identity();
  h.block<3, 3>(3, 3) = Mat3::Identity();
  return h;
}

Mat<12, 12> PelvisKalmanFilter::DoubleSupportR(const PelvisFilterNoise& noise) {
  const double rp = noise.foot_position_m * noise.foot_position_m;
  const double rv = noise.foot_velocity_mps * noise.foot_velocity_mps;
  Mat<12, 12> r = Mat<12, 12>::Zero();
  r.diagonal() << rp, rp, rp, rp, rp, rp, rv, rv, rv, rv, rv, rv;
  return r;
}

Mat6 PelvisKalmanFilter::SingleSupportR(const PelvisFilterNoise& noise) {
  const double rp = noise.foot_position_m * noise.foot_position_m;
  const double rv = noise.foot_velocity_mps * noise.foot_velocity_mps;
  Mat6 r = Mat6::Zero();
  r.diagonal() << rp, rp, rp, rv, rv, rv;
  return r;
}

Status PelvisKalmanFilter::Design(const PelvisFilterNoise& noise, double dt_s) {
  designed_ = false;
  double_ = SteadyStateKalman<kN, 12>{};
  single_ = SteadyStateKalman<kN, 6>{};
  const double vals[] = {dt_s, noise.accel_mps2, noise.position_walk_m_per_sqrt_s,
                         noise.accel_bias_walk_mps2_per_sqrt_s, noise.foot_position_m, noise.foot_velocity_mps};
  for (double v : vals) {
    if (!std::isfinite(v) || !(v > 0.0)) return Status::kInvalidInput;
  }
  const Mat9 f = Transition(dt_s);
  const Mat9 q = ProcessNoise(noise, dt_s);
  // Single support: z = [p; v] (Eq. 3.5 for one foot).
  Status s = DesignSteadyStateKalman<kN, 6>(f, SingleSupportH(), q, SingleSupportR(noise), kMaxRiccatiIterations,
                                            kRiccatiTolerance, &single_);
  if (Ok(s)) {
    // Double support: z = [p_l; p_r; v_l; v_r].
    s = DesignSteadyStateKalman<kN, 12>(f, DoubleSupportH(), q, DoubleSupportR(noise), kMaxRiccatiIterations,
                                        kRiccatiTolerance, &double_);
  }
  if (!Ok(s)) {
    single_ = SteadyStateKalman<kN, 6>{};
    double_ = SteadyStateKalman<kN, 12>{};
    return s;
  }
  designed_ = true;
  return Status::kOk;
}

void PelvisKalmanFilter::Reset(const Vec3& p_world_m, const Vec3& v_world_mps) {
  x_ << p_world_m, v_world_mps, Vec3::Zero();
}

void PelvisKalmanFilter::Predict(const Vec3& a_world_mps2, double dt_s) {
  // Eq. 3.1: p_k = p_{k-1} + v_{k-1} dt, v_k = v_{k-1} + a dt.
  x_.head<3>() += dt_s * x_.segment<3>(3);
  x_.segment<3>(3) += dt_s * (a_world_mps2 - x_.tail<3>());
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
