// sensor_model.h: what the simulated IMU and F/T sensors share: noise, bias and bandwidth
// figures, the seeded white-noise vectors they draw, their 16-bit microsecond clock, the rail
// value of the clamp fault.
#pragma once

#include <cmath>
#include <cstdint>

#include "firmware/core/types.h"
#include "hal/time.h"
#include "sim_host/rng.h"

namespace fw::sim::devices {

// At scale 1 (sim --sensor-noise 1): a MEMS-class IMU and a strain-gauge F/T sensor.
struct SensorNoise {
  double gyro_noise_radps = 2e-3, gyro_bias_radps = 1e-3;
  double accel_noise_mps2 = 2e-2, accel_bias_mps2 = 2e-2;
  double orientation_noise_rad = 1e-3;
  double force_noise_N = 1.0, torque_noise_Nm = 0.1;
  // Bandwidth of the IMU's internal first-order low-pass on rate and acceleration (MEMS IMUs
  // filter before output; it also tames the contact solver's step-to-step jitter), Hz; <= 0:
  // no filter.
  double imu_bandwidth_Hz = 100.0;
  // A gyro bias added to the drawn one (sim --imu-gyro-bias), IMU axes, rad/s; not scaled.
  Vec3 gyro_bias_offset_radps = Vec3::Zero();

  // Every noise and bias figure times s (the bandwidth stays).
  SensorNoise Scaled(double s) const {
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
};

// Three independent normal draws times sigma; no draw at all for sigma <= 0.
inline Vec3 NoiseVec(Rng& rng, double sigma) {
  if (sigma <= 0.0) return Vec3::Zero();
  const double x = rng.Normal(), y = rng.Normal(), z = rng.Normal();
  return sigma * Vec3(x, y, z);
}

// The sample-time field of the sensor frames: the low 16 bits of the microsecond clock.
inline std::uint16_t SensorClockUs16(hal::TimeNs t_ns) {
  return static_cast<std::uint16_t>((t_ns / 1000) & 0xFFFF);
}

// A value far beyond every sensor field's range (the codecs clamp it to full scale and set the
// clamped bit): the reading of a railed sensor, in the sign of the true value.
inline double Railed(double true_value) { return std::copysign(1e9, true_value); }

}  // namespace fw::sim::devices
