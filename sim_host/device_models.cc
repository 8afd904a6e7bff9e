// device_models.cc: simulated MIT actuators, IMU and foot F/T sensors.
#include "sim_host/device_models.h"

#include <cmath>
#include <cstring>

#include "drivers/foot_ft_codec.h"
#include "drivers/imu_codec.h"

namespace fw::sim {
namespace {

double Clamp(double x, double limit) { return x > limit ? limit : (x < -limit ? -limit : x); }

Vec3 NoiseVec(Rng& rng, double sigma) {
  if (sigma <= 0.0) return Vec3::Zero();
  const double x = rng.Normal(), y = rng.Normal(), z = rng.Normal();
  return sigma * Vec3(x, y, z);
}

hal::CanFrame Frame(const drivers::BusConfig& bus, std::uint32_t id, const std::uint8_t* data, std::uint8_t len) {
  hal::CanFrame f = drivers::FrameForBus(bus, id, len);
  std::memcpy(f.data.data(), data, len);
  return f;
}

std::uint16_t MicrosLow16(hal::TimeNs t_ns) { return static_cast<std::uint16_t>((t_ns / 1000) & 0xFFFF); }

}  // namespace

// ---- actuator ---------------------------------------------------------------------------------

ActuatorModel::ActuatorModel(const drivers::DeviceWiring& wiring, const drivers::BusConfig& bus,
                             std::uint16_t reply_id, int joint, double effort_limit,
                             const ActuatorModelOptions& options)
    : wiring_(wiring), bus_(bus), reply_id_(reply_id), joint_(joint), effort_(effort_limit), options_(options),
      lsb_rad_(2.0 * M_PI / std::ldexp(1.0, options.encoder_bits)) {}

bool ActuatorModel::Receive(const hal::CanFrame& f) {
  if (f.id != wiring_.can_id || f.extended()) return false;
  drivers::MitDecodedCommand d;
  if (drivers::DecodeMitCommand(f.data.data(), f.len, wiring_.ranges, &d) != Status::kOk) return true;
  ++frames_received_;
  ++replies_due_;
  switch (d.kind) {
    case drivers::MitFrameKind::kEnterMotorMode: pending_motor_on_ = true; break;
    case drivers::MitFrameKind::kExitMotorMode: pending_motor_on_ = false; break;
    case drivers::MitFrameKind::kSetZero:  // the present position becomes 0
      zero_offset_rad_ += q_at_last_reply_;
      q_enc_prev_step_ -= q_at_last_reply_;
      q_at_last_reply_ = 0.0;
      break;
    case drivers::MitFrameKind::kCommand:
      received_ = d.cmd;
      received_command_ = true;
      break;
  }
  return true;
}

double ActuatorModel::Encoder(const OdeWorld& world) const {
  return std::nearbyint(world.JointPosition(joint_) / lsb_rad_) * lsb_rad_ - zero_offset_rad_;
}

void ActuatorModel::BeginTick(const OdeWorld& world) {
  // Mode frames act at once; commands after options_.latency_ticks ticks.
  motor_on_ = pending_motor_on_;
  if (options_.latency_ticks > 0) {
    if (pending_valid_) {
      active_ = pending_;
      active_valid_ = true;
    }
    pending_ = received_;
    pending_valid_ = received_command_;
  } else if (received_command_) {
    active_ = received_;
    active_valid_ = true;
  }
  received_command_ = false;
  if (!have_prev_) {
    q_enc_prev_step_ = Encoder(world);
    q_at_last_reply_ = q_enc_prev_step_;
    have_prev_ = true;
  }
}

void ActuatorModel::BeforeStep(OdeWorld& world, double h) {
  const double q = Encoder(world);
  implicit_step_ = false;
  double tau = 0.0;
  if (motor_on_ && active_valid_) {
    const hal::JointCommand& c = active_;
    if (options_.implicit_law && c.kd_Nms_per_rad + h * c.kp_Nm_per_rad > 1e-9) {
      kd_eff_ = c.kd_Nms_per_rad + h * c.kp_Nm_per_rad;
      v_target_ = (c.kp_Nm_per_rad * (c.q_rad - q) + c.kd_Nms_per_rad * c.qd_radps + c.tau_ff_Nm) / kd_eff_;
      world.SetJointMotor(joint_, v_target_, kd_eff_, effort_);
      implicit_step_ = true;
    } else {
      const double qd = (q - q_enc_prev_step_) / h;
      tau = Clamp(c.kp_Nm_per_rad * (c.q_rad - q) + c.kd_Nms_per_rad * (c.qd_radps - qd) + c.tau_ff_Nm, effort_);
    }
  }
  if (!implicit_step_) world.SetJointMotor(joint_, 0.0, 0.0, 0.0);
  tau_applied_ = tau;
  const double friction = -options_.viscous_Nms * world.JointVelocity(joint_);
  if (tau != 0.0 || friction != 0.0) world.AddJointEffort(joint_, tau + friction);
  q_enc_prev_step_ = q;
}

void ActuatorModel::AfterStep(const OdeWorld& world, double) {
  if (implicit_step_) tau_applied_ = Clamp(kd_eff_ * (v_target_ - world.JointVelocity(joint_)), effort_);
}

void ActuatorModel::ConfigureFriction(OdeWorld& world) const {
  if (options_.coulomb_Nm > 0.0) world.SetJointFriction(joint_, options_.coulomb_Nm);
}

void ActuatorModel::Reply(const OdeWorld& world, double tick_dt_s, std::vector<hal::CanFrame>* out) {
  // Encoder sample at the end of the tick (the physics state the next controller tick sees).
  const double q = Encoder(world);
  const double qd = (q - q_at_last_reply_) / tick_dt_s;
  q_at_last_reply_ = q;
  for (; replies_due_ > 0; --replies_due_) {
    std::array<std::uint8_t, drivers::kMitReplyLen> payload{};
    IgnoreStatus(drivers::EncodeMitReply(drivers::MitReply{static_cast<std::uint8_t>(wiring_.can_id), q, qd, tau_applied_},
                            wiring_.ranges, &payload), "non-finite plant values are encoded as clamp codes");
    out->push_back(Frame(bus_, reply_id_, payload.data(), drivers::kMitReplyLen));
  }
}

// ---- sensors ----------------------------------------------------------------------------------

SensorNoise SensorNoise::Scaled(double s) const {
  SensorNoise n = *this;
  n.gyro_noise_radps *= s;
  n.gyro_bias_radps *= s;
  n.accel_noise_mps2 *= s;
  n.accel_bias_mps2 *= s;
  n.orientation_noise_rad *= s;
  n.force_noise_N *= s;
  n.torque_noise_Nm *= s;
  return n;
}

ImuModel::ImuModel(const drivers::DeviceWiring& wiring, const drivers::BusConfig& bus, int link, double gravity,
                   const SensorNoise& noise, std::uint64_t seed)
    : wiring_(wiring), bus_(bus), link_(link), gravity_(gravity), noise_(noise), rng_(seed) {
  gyro_bias_ = NoiseVec(rng_, noise_.gyro_bias_radps);
  accel_bias_ = NoiseVec(rng_, noise_.accel_bias_mps2);
}

void ImuModel::BeginTick(const OdeWorld& world) { v_prev_ = world.LinkOriginVelocity(link_); }

hal::CanFrame ImuModel::Sample(const OdeWorld& world, double tick_dt_s, hal::TimeNs t_ns) {
  const Iso3 pose = world.LinkPose(link_);
  const Mat3 r = pose.linear();
  const Vec3 v = world.LinkOriginVelocity(link_);
  const Vec3 a_world = (v - v_prev_) / tick_dt_s;
  drivers::ImuSample s;
  s.sequence = ++sequence_;
  s.sample_time_us = MicrosLow16(t_ns);
  const Vec3 tilt = NoiseVec(rng_, noise_.orientation_noise_rad);
  Quat q(r);
  if (tilt.norm() > 0.0) q = q * Quat(Eigen::AngleAxisd(tilt.norm(), tilt.normalized()));
  q.normalize();
  if (q.w() < 0.0) q.coeffs() *= -1.0;  // one hemisphere, so the frame never flips sign
  s.quat_wxyz = {q.w(), q.x(), q.y(), q.z()};
  const Vec3 gyro_true = r.transpose() * world.LinkAngularVelocity(link_);
  const Vec3 accel_true = r.transpose() * (a_world + Vec3(0, 0, gravity_));
  if (!filter_started_ || noise_.imu_bandwidth_Hz <= 0.0) {
    gyro_filtered_ = gyro_true;
    accel_filtered_ = accel_true;
    filter_started_ = true;
  } else {
    const double tau = 1.0 / (2.0 * M_PI * noise_.imu_bandwidth_Hz);
    const double alpha = tick_dt_s / (tick_dt_s + tau);
    gyro_filtered_ += alpha * (gyro_true - gyro_filtered_);
    accel_filtered_ += alpha * (accel_true - accel_filtered_);
  }
  const Vec3 gyro = gyro_filtered_ + gyro_bias_ + NoiseVec(rng_, noise_.gyro_noise_radps);
  const Vec3 accel = accel_filtered_ + accel_bias_ + NoiseVec(rng_, noise_.accel_noise_mps2);
  s.gyro_radps = {gyro.x(), gyro.y(), gyro.z()};
  s.accel_mps2 = {accel.x(), accel.y(), accel.z()};
  std::array<std::uint8_t, drivers::kImuFrameLen> payload{};
  IgnoreStatus(drivers::EncodeImuFrame(s, &payload), "non-finite plant values are encoded as clamp codes");
  return Frame(bus_, wiring_.can_id, payload.data(), drivers::kImuFrameLen);
}

FootFtModel::FootFtModel(const drivers::DeviceWiring& wiring, const drivers::BusConfig& bus, int sole_link,
                         const SensorNoise& noise, std::uint64_t seed)
    : wiring_(wiring), bus_(bus), sole_link_(sole_link), noise_(noise), rng_(seed) {}

void FootFtModel::BeginTick() {
  force_sum_.setZero();
  torque_sum_.setZero();
  steps_ = 0;
}

void FootFtModel::AfterStep(const OdeWorld& world) {
  const ContactWrench w = world.LinkContactWrench(sole_link_);
  force_sum_ += w.force_world;
  torque_sum_ += w.torque_world_origin;
  ++steps_;
}

hal::CanFrame FootFtModel::Sample(const OdeWorld& world, hal::TimeNs t_ns) {
  const Iso3 sole = world.LinkPose(sole_link_);
  const double n = steps_ > 0 ? static_cast<double>(steps_) : 1.0;
  const Vec3 f = force_sum_ / n;
  const Vec3 tau_origin = torque_sum_ / n;
  const Vec3 tau_sole = tau_origin - sole.translation().cross(f);  // about the sole origin
  force_world_ = f;
  force_sole_ = sole.linear().transpose() * f;
  torque_sole_ = sole.linear().transpose() * tau_sole;
  const Vec3 fn = force_sole_ + NoiseVec(rng_, noise_.force_noise_N);
  const Vec3 tn = torque_sole_ + NoiseVec(rng_, noise_.torque_noise_Nm);
  drivers::FootFtSample s;
  s.sequence = ++sequence_;
  s.sample_time_us = MicrosLow16(t_ns);
  s.force_N = {fn.x(), fn.y(), fn.z()};
  s.torque_Nm = {tn.x(), tn.y(), tn.z()};
  std::array<std::uint8_t, drivers::kFootFtFrameLen> payload{};
  IgnoreStatus(drivers::EncodeFootFtFrame(s, &payload), "non-finite plant values are encoded as clamp codes");
  return Frame(bus_, wiring_.can_id, payload.data(), drivers::kFootFtFrameLen);
}

}  // namespace fw::sim
