// imu.h: the device side of the pelvis IMU: samples an ImuSource at the end of every tick,
// adds its low-pass, bias and white noise, and streams the CAN FD frame (sensor_device.h:
// numbering, faults, frame).
#pragma once

#include "drivers/imu_codec.h"
#include "sim_host/devices/plant.h"
#include "sim_host/devices/sensor_device.h"

namespace fw::sim::devices {

// Measurement: the source's orientation turned by a small random tilt (white, noise.
// orientation_noise_rad per axis) and renormalised to the w >= 0 hemisphere; rate and specific
// force through a first-order low-pass of noise.imu_bandwidth_Hz (started at the first sample),
// plus a constant bias drawn at construction (plus noise.gyro_bias_offset_radps) and white noise.
class ImuDevice final : public SensorDevice<drivers::ImuSample, ImuSource> {
 public:
  ImuDevice(const SensorConfig& config, ImuSource* source);
  // Samples at sensor time t_ns; false when the faults keep the frame off the wire.
  bool Sample(hal::TimeNs t_ns, double tick_dt_s, hal::CanFrame* out);
  // The constant biases of its rate and specific force (ground truth), IMU axes.
  const Vec3& gyro_bias_radps() const { return gyro_bias_; }
  const Vec3& accel_bias_mps2() const { return accel_bias_; }

 private:
  Rng rng_;
  Vec3 gyro_bias_, accel_bias_;
  Vec3 gyro_filtered_ = Vec3::Zero(), accel_filtered_ = Vec3::Zero();
  bool filter_started_ = false;
};

}  // namespace fw::sim::devices
