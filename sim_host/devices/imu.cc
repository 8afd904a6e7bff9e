// imu.cc: the simulated IMU (measurement model, frame, faults).
#include "sim_host/devices/imu.h"

#include <cmath>
#include <cstring>
#include <limits>

namespace fw::sim::devices {

ImuDevice::ImuDevice(const ImuConfig& config, ImuSource* source)
    : config_(config), source_(source), rng_(config.seed), wire_(config.fault_seed) {
  gyro_bias_ = NoiseVec(rng_, config_.noise.gyro_bias_radps);
  accel_bias_ = NoiseVec(rng_, config_.noise.accel_bias_mps2);
}

bool ImuDevice::SetFaults(const SensorFaults& faults) {
  if (!wire_.Set(faults.wire)) return false;
  faults_ = faults;
  if (faults.value != SensorValueFault::kStuck) stuck_latched_ = false;
  return true;
}

bool ImuDevice::Sample(hal::TimeNs t_ns, double tick_dt_s, hal::CanFrame* out) {
  const SensorNoise& noise = config_.noise;
  const ImuTruth truth = source_->Sample(tick_dt_s);
  drivers::ImuSample s;
  s.sequence = ++sequence_;
  s.sample_time_us = SensorClockUs16(t_ns);
  const Vec3 tilt = NoiseVec(rng_, noise.orientation_noise_rad);
  Quat q = truth.orientation;
  if (tilt.norm() > 0.0) q = q * Quat(Eigen::AngleAxisd(tilt.norm(), tilt.normalized()));
  q.normalize();
  if (q.w() < 0.0) q.coeffs() *= -1.0;  // one hemisphere, so the frame never flips sign
  s.quat_wxyz = {q.w(), q.x(), q.y(), q.z()};
  if (!filter_started_ || noise.imu_bandwidth_Hz <= 0.0) {
    gyro_filtered_ = truth.gyro_radps;
    accel_filtered_ = truth.specific_force_mps2;
    filter_started_ = true;
  } else {
    const double tau = 1.0 / (2.0 * M_PI * noise.imu_bandwidth_Hz);
    const double alpha = tick_dt_s / (tick_dt_s + tau);
    gyro_filtered_ += alpha * (truth.gyro_radps - gyro_filtered_);
    accel_filtered_ += alpha * (truth.specific_force_mps2 - accel_filtered_);
  }
  const Vec3 gyro = gyro_filtered_ + gyro_bias_ + NoiseVec(rng_, noise.gyro_noise_radps);
  const Vec3 accel = accel_filtered_ + accel_bias_ + NoiseVec(rng_, noise.accel_noise_mps2);
  s.gyro_radps = {gyro.x(), gyro.y(), gyro.z()};
  s.accel_mps2 = {accel.x(), accel.y(), accel.z()};

  switch (faults_.value) {
    case SensorValueFault::kNone: break;
    case SensorValueFault::kNaN: {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      s.quat_wxyz = {nan, nan, nan, nan};
      s.gyro_radps = {nan, nan, nan};
      s.accel_mps2 = {nan, nan, nan};
      break;
    }
    case SensorValueFault::kStuck:
      if (!stuck_latched_) {
        stuck_ = last_;
        stuck_latched_ = true;
      }
      s.quat_wxyz = stuck_.quat_wxyz;
      s.gyro_radps = stuck_.gyro_radps;
      s.accel_mps2 = stuck_.accel_mps2;
      break;
    case SensorValueFault::kClamp:
      for (double& v : s.gyro_radps) v = Railed(v);
      for (double& v : s.accel_mps2) v = Railed(v);
      break;
  }
  last_ = s;

  std::array<std::uint8_t, drivers::kImuFrameLen> payload{};
  // Non-finite values (the NaN fault) go out as the codec defines them: zeros, valid bit clear.
  (void)drivers::EncodeImuFrame(s, &payload);
  *out = drivers::FrameForBus(config_.bus, config_.wiring.can_id, drivers::kImuFrameLen);
  std::memcpy(out->data.data(), payload.data(), payload.size());
  return wire_.Transmit(out);
}

}  // namespace fw::sim::devices
