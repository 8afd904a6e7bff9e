// imu_codec.h: the pelvis IMU's CAN FD frame (orientation, angular rate, specific force).
#pragma once

#include <array>
#include <cstdint>

#include "hal/status.h"

namespace fw::drivers {

// One IMU sample as the sensor reports it. Orientation of the IMU frame in the world (z up),
// unit quaternion scalar first; rate and specific force in the IMU frame.
struct ImuSample {
  std::uint8_t sequence = 0;        // +1 per sample, wraps at 256
  std::uint16_t sample_time_us = 0; // low 16 bits of the sensor's microsecond clock
  bool orientation_valid = true;
  std::array<double, 4> quat_wxyz{1.0, 0.0, 0.0, 0.0};
  std::array<double, 3> gyro_radps{};
  std::array<double, 3> accel_mps2{};
};

// Frame: CAN FD, 24 bytes, big-endian (see drivers/README.md for the table).
//   0 sequence u8 | 1 status u8 (bit0 orientation valid, bit1 gyro clamped, bit2 accel clamped)
//   2-3 sample time u16 us | 4-11 qw qx qy qz i16, LSB 1/32767 | 12-17 wx wy wz i16, LSB 1e-3
//   rad/s (+-32.767 rad/s) | 18-23 ax ay az i16, LSB 4e-3 m/s^2 (+-131 m/s^2, 13 g)
inline constexpr std::uint8_t kImuFrameLen = 24;
inline constexpr double kImuQuatLsb = 1.0 / 32767.0;
inline constexpr double kImuGyroLsb_radps = 1e-3;
inline constexpr double kImuAccelLsb_mps2 = 4e-3;
inline constexpr std::uint8_t kImuStatusOrientationValid = 1u << 0;
inline constexpr std::uint8_t kImuStatusGyroClamped = 1u << 1;
inline constexpr std::uint8_t kImuStatusAccelClamped = 1u << 2;

// kOk; kInvalidInput when a value is non-finite (it is sent as 0 and its clamped flag set,
// orientation as identity with the valid bit clear). Out-of-range values clamp and set the flag.
Status EncodeImuFrame(const ImuSample& sample, std::array<std::uint8_t, kImuFrameLen>* out);
// kParseError for a wrong length or a quaternion whose decoded norm is outside [0.99, 1.01]
// (then *out is unchanged); on success the quaternion is renormalised. *status_out gets the
// status byte (may be null).
Status DecodeImuFrame(const std::uint8_t* data, std::uint8_t len, ImuSample* out,
                              std::uint8_t* status_out);

}  // namespace fw::drivers
