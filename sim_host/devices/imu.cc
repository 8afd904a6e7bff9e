// imu.cc: the simulated IMU's measurement model.
#include "sim_host/devices/imu.h"

#include <cmath>

namespace fw::sim::devices {

ImuDevice::ImuDevice(const SensorConfig& config, ImuSource* source)
    : SensorDevice(config, source), rng_(config.seed) {
  gyro_bias_ = NoiseVec(rng_, config_.noise.gyro_bias_radps) + config_.noise.gyro_bias_offset_radps;
  accel_bias_ = NoiseVec(rng_, config_.noise.accel_bias_mps2);
}

bool ImuDevice::Sample(hal::TimeNs t_ns, double tick_dt_s, hal::CanFrame* out) {
  const SensorNoise& noise = config_.noise;
  const ImuTruth truth = source_->Sample(tick_dt_s);
  drivers::ImuSample s;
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
  return Send(s, t_ns, out);
}

}  // namespace fw::sim::devices
