// state_estimator.cc: the per-tick estimator pipeline (see state_estimator.h).
#include "firmware/estimation/state_estimator.h"

#include "firmware/estimation/plausibility.h"

#include <algorithm>
#include <cmath>

namespace fw::estimation {
namespace {

bool Finite3(const std::array<double, 3>& a) {
  return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]);
}

// A foot wrench the estimator may use: valid (not frozen, not too old) and finite.
bool UsableWrench(const hal::WrenchMeasurement& w) {
  return w.freshness.valid && Finite3(w.force_N) && Finite3(w.torque_Nm);
}
Vec3 ToVec3(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }

// A tick counts as plausible between 0 and this many nominal ticks (longer gaps: nominal dt).
constexpr double kMaxTickGap = 20.0;

// Every foot has a sole frame of the model (the constructor copies them), so the sole frame
// queries cannot fail.
static_assert(RobotModel::kNumSoles >= static_cast<int>(hal::kNumFeet),
              "a foot without a sole frame");
constexpr const char* kSoleFramesChecked = "every foot has a model sole frame (static_assert)";

}  // namespace

StateEstimator::StateEstimator() {
  for (int f = 0; f < static_cast<int>(hal::kNumFeet); ++f) {
    sole_frame_[static_cast<std::size_t>(f)] =
        f < RobotModel::kNumSoles ? RobotModel::kSoles[static_cast<std::size_t>(f)].frame : -1;
  }
  for (auto& r : sole_rot_) r.setIdentity();
  for (auto& v : sole_rel_pos_) v.setZero();
  for (auto& v : sole_rel_vel_) v.setZero();
  for (auto& v : anchor_) v.setZero();
}

Status StateEstimator::Configure(const EstimatorConfig& config) {
  configured_ = false;
  config_ = config;
  if (kNumJoints > static_cast<int>(hal::kMaxJoints)) return Status::kCapacityExceeded;
  if (RobotModel::kNumSoles < 2 || sole_frame_[0] < 0 || sole_frame_[1] < 0) return Status::kNotFound;
  const double scalars[] = {config.dt_s, config.gravity_mps2, config.lipm_height_m};
  for (double v : scalars) {
    if (!std::isfinite(v) || !(v > 0.0)) return Status::kInvalidInput;
  }
  if (!std::isfinite(config.com_offset_settle_s) || config.com_offset_settle_s < 0.0 ||
      !std::isfinite(config.contact.on_N) || !std::isfinite(config.contact.off_N) ||
      !(config.contact.on_N > config.contact.off_N) || !config.imu_rot_in_base.allFinite() ||
      !config.imu_pos_in_base_m.allFinite() || !config.initial_soles_xy_m.allFinite() ||
      !std::isfinite(config.initial_ground_z_m) || config.frozen_sensor.min_repeats < 1 ||
      !std::isfinite(config.frozen_sensor.imu_rotation_rad) || !(config.frozen_sensor.imu_rotation_rad > 0.0) ||
      !std::isfinite(config.frozen_sensor.ft_other_change_N) || !(config.frozen_sensor.ft_other_change_N > 0.0)) {
    return Status::kInvalidInput;
  }
  // The IMU mounting must be a rotation.
  const Mat3& r = config.imu_rot_in_base;
  if ((r.transpose() * r - Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-6 || r.determinant() < 0.0) {
    return Status::kInvalidInput;
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const auto i = static_cast<std::size_t>(j);
    BiquadCoefficients c;
    if (!Ok(DesignButterworth2(config.velocity_cutoff_Hz[i], config.dt_s, &c))) return Status::kInvalidInput;
    if (!std::isfinite(config.joint_compliance_rad_per_Nm[i])) return Status::kInvalidInput;
    rate_filters_[i].SetCoefficients(c);
  }
  Status s = pelvis_.Design(config.pelvis_noise, config.dt_s);
  if (!Ok(s)) return s;
  s = com_.Design(config.com_noise, config.lipm_height_m, config.gravity_mps2, config.dt_s);
  if (!Ok(s)) return s;
  s = gyro_bias_.Configure(config.gyro_bias);
  if (!Ok(s)) return s;
  detector_.Configure(config.contact);
  dyn_.SetGravity(Vec3(0.0, 0.0, -config.gravity_mps2));
  configured_ = true;
  invalid_ticks_ = stale_ticks_ = 0;
  implausible_joint_samples_ = implausible_imu_samples_ = time_not_advancing_ticks_ = 0;
  frozen_imu_samples_ = frozen_foot_samples_ = 0;
  Reset();
  return Status::kOk;
}

void StateEstimator::Reset() {
  initialised_ = false;
  imu_seen_ = false;
  imu_accept_tick_ = 0;
  joint_seen_.fill(false);
  for (Butterworth2& f : rate_filters_) f.Reset();
  detector_.Reset();
  frozen_.Reset();
  planned_contact_set_ = false;
  gyro_bias_.Reset();
  contact_ = ContactState::kNone;
  contact_time_s_ = 0.0;
  tick_ = 0;
  q_rad_.setZero();
  qd_raw_.setZero();
  qd_filt_.setZero();
  tau_Nm_.setZero();
  base_quat_ = Quat::Identity();
  base_rot_.setIdentity();
  omega_base_.setZero();
  omega_prev_world_.setZero();
  acc_world_.setZero();
  out_ = EstimatorOutput{};
}

void StateEstimator::SetContactOverride(ContactState contact) {
  override_active_ = true;
  override_contact_ = contact;
}

void StateEstimator::ClearContactOverride() { override_active_ = false; }

void StateEstimator::SetPlannedContact(const std::array<bool, hal::kNumFeet>& in_contact) {
  planned_contact_set_ = true;
  planned_contact_ = in_contact;
}

void StateEstimator::ReadJoints(const hal::SensorFrame& s, std::uint32_t* flags) {
  const int n = std::min<int>(s.num_joints, kNumJoints);
  if (s.num_joints != kNumJoints) *flags |= kFlagFrameMismatch | kFlagJointInvalid;
  for (int j = 0; j < kNumJoints; ++j) {
    const auto i = static_cast<std::size_t>(j);
    if (j < n) {
      const hal::JointMeasurement& m = s.joints[i];
      if (!m.freshness.valid) {
        *flags |= kFlagJointInvalid;
      } else if (!std::isfinite(m.q_rad) || !std::isfinite(m.qd_radps) || !std::isfinite(m.tau_Nm)) {
        *flags |= kFlagJointInvalid;
      } else if (!JointSamplePlausible(m.q_rad, m.qd_radps, RobotModel::kJoints[i].lower, RobotModel::kJoints[i].upper,
                                       RobotModel::kJoints[i].velocity_limit, config_.plausibility)) {
        *flags |= kFlagJointInvalid | kFlagJointImplausible;
        ++implausible_joint_samples_;
      } else {
        if (m.freshness.stale) *flags |= kFlagJointStale;
        // Eq. 3.56: q_c = q - K_e tau.
        q_rad_(j) = m.q_rad - config_.joint_compliance_rad_per_Nm[i] * m.tau_Nm;
        qd_raw_(j) = m.qd_radps;
        tau_Nm_(j) = m.tau_Nm;
        joint_seen_[i] = true;
      }
    }
    // The filter runs every tick on the last good rate (a held value, never a NaN).
    qd_filt_(j) = joint_seen_[i] ? rate_filters_[i].Step(qd_raw_(j)) : 0.0;
  }
  for (bool seen : joint_seen_) {
    if (!seen) *flags |= kFlagJointInvalid;
  }
}

bool StateEstimator::ReadImu(const hal::SensorFrame& s, std::uint32_t* flags) {
  const hal::ImuMeasurement& imu = s.imu;
  const Quat q_imu(imu.quat_wxyz[0], imu.quat_wxyz[1], imu.quat_wxyz[2], imu.quat_wxyz[3]);
  const double qn = q_imu.norm();
  if (!imu.freshness.valid || !std::isfinite(qn) || !(qn > 0.5) || !Finite3(imu.gyro_radps) ||
      !Finite3(imu.accel_mps2)) {
    *flags |= kFlagImuInvalid;
    acc_world_.setZero();  // prediction without acceleration; orientation and rate held
    return false;
  }
  if (frozen_.ImuSampleFrozen(imu)) {  // stuck: rejected like a non-finite sample
    *flags |= kFlagImuInvalid | kFlagImuFrozen;
    ++frozen_imu_samples_;
    acc_world_.setZero();
    return false;
  }
  const Mat3 r_imu = q_imu.normalized().toRotationMatrix();   // IMU axes -> world
  Quat base_quat = Quat(Mat3(r_imu * config_.imu_rot_in_base.transpose())).normalized();  // base -> world
  if (base_quat.w() < 0.0) base_quat.coeffs() *= -1.0;
  const Vec3 omega_base = config_.imu_rot_in_base * ToVec3(imu.gyro_radps);
  // Finite but impossible: rejected like a non-finite sample (orientation and rate held). The
  // orientation may move from the last accepted one only as far as the gyro explains.
  const double since_accept_s = static_cast<double>(tick_ - imu_accept_tick_) * config_.dt_s;
  if (!ImuSamplePlausible(q_imu, ToVec3(imu.gyro_radps), ToVec3(imu.accel_mps2), config_.plausibility) ||
      (imu_seen_ && !OrientationStepPlausible(base_quat_, base_quat, omega_base_.norm(), omega_base.norm(),
                                              since_accept_s, config_.plausibility))) {
    *flags |= kFlagImuInvalid | kFlagImuImplausible;
    ++implausible_imu_samples_;
    acc_world_.setZero();
    return false;
  }
  imu_accept_tick_ = tick_;
  const bool too_old = imu.freshness.missed_cycles > config_.imu_max_missed_cycles;
  if (too_old) *flags |= kFlagImuStale;
  base_quat_ = base_quat;
  base_rot_ = base_quat_.toRotationMatrix();
  omega_base_ = omega_base;
  const Vec3 omega_world = base_rot_ * omega_base_;
  // Specific force f = a - g in IMU axes: a_imu = R_imu f + g (g = (0, 0, -gravity)).
  Vec3 a_imu = r_imu * ToVec3(imu.accel_mps2);
  a_imu.z() -= config_.gravity_mps2;
  // Move from the IMU origin to the pelvis origin: a_o = a_imu - alpha x r - w x (w x r).
  const Vec3 r_world = base_rot_ * config_.imu_pos_in_base_m;
  const Vec3 alpha = imu_seen_ ? Vec3((omega_world - omega_prev_world_) / config_.dt_s) : Vec3::Zero();
  acc_world_ = a_imu - alpha.cross(r_world) - omega_world.cross(omega_world.cross(r_world));
  omega_prev_world_ = omega_world;
  imu_seen_ = true;
  if (too_old) acc_world_.setZero();  // an old acceleration is not integrated over and over
  return !too_old;
}

void StateEstimator::ComputeRelativeKinematics() {
  Vec<RobotModel::kNq> q_rel;
  q_rel.head<3>().setZero();
  q_rel(3) = base_quat_.w();
  q_rel(4) = base_quat_.x();
  q_rel(5) = base_quat_.y();
  q_rel(6) = base_quat_.z();
  q_rel.tail<kNumJoints>() = q_rad_;
  Vec<RobotModel::kNv> v_rel;
  v_rel.head<3>().setZero();
  v_rel.segment<3>(3) = omega_base_;
  v_rel.tail<kNumJoints>() = config_.kinematics_use_filtered_rates ? qd_filt_ : qd_raw_;
  IgnoreStatus(dyn_.ComputeKinematics(q_rel),
               "inputs are finite and the quaternion normalised here");
  IgnoreStatus(dyn_.ComputeVelocityTerms(v_rel), "inputs are finite here");
  for (std::size_t f = 0; f < hal::kNumFeet; ++f) {
    IgnoreStatus(dyn_.FramePlacement(sole_frame_[f], &sole_rot_[f], &sole_rel_pos_[f]),
                 kSoleFramesChecked);
    Vec6 vel;
    IgnoreStatus(dyn_.FrameVelocity(sole_frame_[f], &vel), kSoleFramesChecked);
    sole_rel_vel_[f] = vel.head<3>();
  }
  com_rel_ = dyn_.CoM();
  com_rel_vel_ = dyn_.CoMVelocity();
}

void StateEstimator::Initialise() {
  ComputeRelativeKinematics();
  const Vec3 mid = 0.5 * (sole_rel_pos_[0] + sole_rel_pos_[1]);
  const Vec3 target(config_.initial_soles_xy_m.x(), config_.initial_soles_xy_m.y(), config_.initial_ground_z_m);
  // Feet assumed still: the pelvis moves opposite to their velocity relative to it.
  const Vec3 v0 = -0.5 * (sole_rel_vel_[0] + sole_rel_vel_[1]);
  pelvis_.Reset(target - mid, v0);
  const Vec3 com = target - mid + com_rel_;
  const Vec3 com_vel = v0 + com_rel_vel_;
  com_.Reset(com.head<2>(), com_vel.head<2>());
  contact_ = ContactState::kNone;
  contact_time_s_ = 0.0;
  initialised_ = true;
}

void StateEstimator::UpdateComOffset(double dt_s) {
  ComOffsetOutput& co = out_.com_offset;
  const Vec3 p = pelvis_.position();
  const Vec3 v = pelvis_.velocity();
  co.com_fk_world_m = p + com_rel_;
  co.com_vel_fk_world_mps = v + com_rel_vel_;
  // In contact the CoM velocity is taken relative to the stance feet (assumed still): pure leg
  // kinematics and gyro, free of the pelvis filter's IMU-driven velocity error.
  {
    Vec3 stance_vel = Vec3::Zero();
    int n = 0;
    for (std::size_t f = 0; f < hal::kNumFeet; ++f) {
      if (!InContact(contact_, f)) continue;
      stance_vel += sole_rel_vel_[f];
      ++n;
    }
    if (n > 0) co.com_vel_fk_world_mps = com_rel_vel_ - stance_vel / n;
  }
  // Net wrench of the stance feet about the world origin, world axes.
  Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
  double z_sum = 0.0;
  int feet = 0;
  bool blind_stance = false;  // a stance foot whose wrench cannot be used: the CoP is unknown
  for (std::size_t f = 0; f < hal::kNumFeet; ++f) {
    const hal::WrenchMeasurement& w = feet_[f];
    if (!InContact(contact_, f)) continue;
    if (!UsableWrench(w)) {
      blind_stance = true;
      continue;
    }
    const Vec3 sole_pos = p + sole_rel_pos_[f];
    const Vec3 fw = sole_rot_[f] * ToVec3(w.force_N);
    force += fw;
    torque += sole_pos.cross(fw) + sole_rot_[f] * ToVec3(w.torque_Nm);
    z_sum += sole_pos.z();
    ++feet;
  }
  co.cop_valid = feet > 0 && !blind_stance && force.z() > config_.contact.off_N;
  if (co.cop_valid) {
    const double z0 = z_sum / feet;
    // CoP on the plane z = z0: tau_x = p_y F_z - z0 F_y, tau_y = z0 F_x - p_x F_z.
    co.cop_world_m = Vec2((z0 * force.x() - torque.y()) / force.z(), (torque.x() + z0 * force.y()) / force.z());
    const double z = co.com_fk_world_m.z() - z0;
    co.lipm_height_m = z > 0.1 ? z : config_.lipm_height_m;
    com_.Step(co.cop_world_m, co.com_fk_world_m.head<2>(), co.com_vel_fk_world_mps.head<2>(), dt_s);
    contact_time_s_ += dt_s;
  } else {
    com_.Hold(co.com_fk_world_m.head<2>(), co.com_vel_fk_world_mps.head<2>());
    if (co.lipm_height_m <= 0.0) co.lipm_height_m = config_.lipm_height_m;
  }
  const Vec2 e = com_.offset_m();
  co.offset_world_m = Vec3(e.x(), e.y(), 0.0);
  // Eq. 3.44: F_err = sum(m_i) g / z * x_err.
  co.force_world_N = (RobotModel::kTotalMass_kg * config_.gravity_mps2 / co.lipm_height_m) * co.offset_world_m;
  co.valid = contact_time_s_ >= config_.com_offset_settle_s;
}

void StateEstimator::WriteOutput(const hal::SensorFrame& s, std::uint32_t flags) {
  out_.t_ns = s.t_ns;
  out_.tick = tick_;
  const Vec3 p = pelvis_.position();
  const Vec3 v = pelvis_.velocity();
  out_.q.head<3>() = p;
  out_.q(3) = base_quat_.w();
  out_.q(4) = base_quat_.x();
  out_.q(5) = base_quat_.y();
  out_.q(6) = base_quat_.z();
  out_.q.tail<kNumJoints>() = q_rad_;
  out_.v.head<3>() = base_rot_.transpose() * v;
  out_.v.segment<3>(3) = omega_base_;
  out_.v.tail<kNumJoints>() = qd_filt_;
  out_.base_pos_world_m = p;
  out_.base_vel_world_mps = v;
  out_.base_rot_world = base_rot_;
  out_.base_angvel_world_radps = base_rot_ * omega_base_;
  out_.base_acc_world_mps2 = acc_world_;
  out_.joint_q_rad = q_rad_;
  out_.joint_qd_raw_radps = qd_raw_;
  out_.joint_tau_Nm = tau_Nm_;
  out_.contact = contact_;
  for (std::size_t f = 0; f < hal::kNumFeet; ++f) {
    const double fz = feet_[f].force_N[2];
    const bool rejected = s.foot_wrench[f].freshness.valid && !feet_[f].freshness.valid;
    out_.foot_fz_N[f] = std::isfinite(fz) && !rejected ? fz : 0.0;
    out_.foot_ft_usable[f] = UsableWrench(feet_[f]);
    out_.sole_pos_world_m[f] = p + sole_rel_pos_[f];
    out_.sole_rot_world[f] = sole_rot_[f];
    out_.sole_anchor_world_m[f] = anchor_[f];
  }
  if (!out_.com_offset.valid) flags |= kFlagComOffsetSettling;
  EstimatorHealth& h = out_.health;
  h.flags = flags;
  const bool invalid =
      (flags & (kFlagImuInvalid | kFlagJointInvalid | kFlagFootInvalid | kFlagFrameMismatch | kFlagTimeNotAdvancing)) != 0;
  const bool stale = (flags & (kFlagImuStale | kFlagJointStale)) != 0;
  h.status = invalid ? Status::kInvalidInput : (stale ? Status::kStale : Status::kOk);
  h.valid = (flags & (kFlagImuInvalid | kFlagImuStale | kFlagJointInvalid | kFlagFrameMismatch | kFlagTimeNotAdvancing)) == 0;
  if (invalid) ++invalid_ticks_;
  else if (stale) ++stale_ticks_;
  h.invalid_input_ticks = invalid_ticks_;
  h.stale_ticks = stale_ticks_;
  h.implausible_joint_samples = implausible_joint_samples_;
  h.implausible_imu_samples = implausible_imu_samples_;
  h.time_not_advancing_ticks = time_not_advancing_ticks_;
  h.frozen_imu_samples = frozen_imu_samples_;
  h.frozen_foot_samples = frozen_foot_samples_;
}

Status StateEstimator::Step(const hal::SensorFrame& s, EstimatorOutput* out) {
  if (!configured_) {
    *out = EstimatorOutput{};
    return out->health.status;
  }
  ++tick_;
  std::uint32_t flags = 0;
  ReadJoints(s, &flags);
  const bool imu_ok = ReadImu(s, &flags);
  feet_ = s.foot_wrench;
  for (std::size_t f = 0; f < hal::kNumFeet; ++f) {
    hal::WrenchMeasurement& w = feet_[f];
    if (w.freshness.valid && frozen_.FootSampleFrozen(f, w)) {  // stuck: rejected like a non-finite sample
      w.freshness.valid = false;
      flags |= kFlagFootFrozen;
      ++frozen_foot_samples_;
    }
    if (w.freshness.missed_cycles > config_.foot_max_missed_cycles) w.freshness.valid = false;  // too old
    if (!UsableWrench(w)) flags |= kFlagFootInvalid;
  }

  bool just_initialised = false;
  if (!initialised_) {
    const bool joints_ok = (flags & kFlagJointInvalid) == 0;
    if (!imu_ok || !joints_ok) {
      // Not yet: neutral configuration, zero velocity, health says why.
      const std::uint64_t invalid = invalid_ticks_, stale = stale_ticks_;
      out_ = EstimatorOutput{};
      out_.t_ns = s.t_ns;
      out_.tick = tick_;
      out_.health.flags = flags | kFlagNotInitialised;
      out_.health.invalid_input_ticks = invalid;
      out_.health.stale_ticks = stale;
      *out = out_;
      return out->health.status;
    }
    Initialise();
    just_initialised = true;
  }

  // First tick: nothing to measure the step against, the nominal dt is used.
  double dt_s = config_.dt_s;
  if (!just_initialised) {
    dt_s = static_cast<double>(s.t_ns - last_t_ns_) * 1e-9;
    if (!(dt_s > 0.0)) {  // frozen or stepping back: the estimate is not valid for this tick
      flags |= kFlagBadTimeStep | kFlagTimeNotAdvancing;
      ++time_not_advancing_ticks_;
      dt_s = config_.dt_s;
    } else if (dt_s > kMaxTickGap * config_.dt_s) {
      flags |= kFlagBadTimeStep;
      dt_s = config_.dt_s;
    }
  }
  last_t_ns_ = s.t_ns;

  ComputeRelativeKinematics();
  ContactState detected = detector_.Update(feet_);
  if (planned_contact_set_) {  // blind feet: the plan's contact instead of the held detection
    std::array<bool, hal::kNumFeet> c{InContact(detected, 0), InContact(detected, 1)};
    for (std::size_t f = 0; f < hal::kNumFeet; ++f) {
      const hal::WrenchMeasurement& w = feet_[f];
      if (!w.freshness.valid || !std::isfinite(w.force_N[2])) c[f] = planned_contact_[f];
    }
    detected = MakeContactState(c[0], c[1]);
  }
  const ContactState previous = contact_;
  contact_ = override_active_ ? override_contact_ : detected;

  // Eq. 3.1: prediction with the IMU acceleration (zero when the IMU is unusable).
  pelvis_.Predict(acc_world_, dt_s);
  // A foot that just touched down is anchored where the estimate puts it (c_eta of Eq. 3.3).
  std::array<Vec3, hal::kNumFeet> pos_meas, vel_meas;
  for (std::size_t f = 0; f < hal::kNumFeet; ++f) {
    if (InContact(contact_, f) && !InContact(previous, f)) anchor_[f] = pelvis_.position() + sole_rel_pos_[f];
    pos_meas[f] = anchor_[f] - sole_rel_pos_[f];
    vel_meas[f] = -sole_rel_vel_[f];
  }
  pelvis_.Update(contact_, pos_meas, vel_meas);
  if (contact_ == ContactState::kNone) flags |= kFlagNoContact;

  UpdateComOffset(dt_s);
  {
    std::array<Mat3, hal::kNumFeet> sole_in_base;  // joint angles only: IMU-free
    for (std::size_t f = 0; f < hal::kNumFeet; ++f) sole_in_base[f] = base_rot_.transpose() * sole_rot_[f];
    frozen_.Update(s.imu, s.foot_wrench, sole_in_base, contact_, config_.frozen_sensor);
    const bool joints_fresh = (flags & (kFlagJointInvalid | kFlagJointStale)) == 0;
    gyro_bias_.Update(omega_base_, sole_in_base, imu_ok && joints_fresh && contact_ == ContactState::kDouble,
                      qd_filt_.cwiseAbs().maxCoeff(), dt_s, config_.imu_rot_in_base);
    out_.gyro_bias = gyro_bias_.output();
  }
  WriteOutput(s, flags);
  *out = out_;
  return out->health.status;
}

}  // namespace fw::estimation
