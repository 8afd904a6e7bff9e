// foot_ft_codec.h: the 6-axis foot force/torque sensor's CAN FD frame.
#pragma once

#include <array>
#include <cstdint>

#include "hal/status.h"

namespace fw::drivers {

// One F/T sample: the wrench the environment exerts on the foot, in the sole frame (origin at
// the sole centre, x forward, z up out of the sole).
struct FootFtSample {
  std::uint8_t sequence = 0;         // +1 per sample, wraps at 256
  std::uint16_t sample_time_us = 0;  // low 16 bits of the sensor's microsecond clock
  std::array<double, 3> force_N{};
  std::array<double, 3> torque_Nm{};
};

// Frame: CAN FD, 16 bytes, big-endian (see drivers/README.md).
//   0 sequence u8 | 1 status u8 (bit0 valid, bit1 force clamped, bit2 torque clamped)
//   2-3 sample time u16 us | 4-9 fx fy fz i16, LSB 0.25 N (+-8191.75 N, 4.8x the weight of a
//   175 kg robot) | 10-15 tx ty tz i16, LSB 0.02 Nm (+-655.34 Nm)
inline constexpr std::uint8_t kFootFtFrameLen = 16;
inline constexpr double kFootFtForceLsb_N = 0.25;
inline constexpr double kFootFtTorqueLsb_Nm = 0.02;
inline constexpr std::uint8_t kFootFtStatusValid = 1u << 0;
inline constexpr std::uint8_t kFootFtStatusForceClamped = 1u << 1;
inline constexpr std::uint8_t kFootFtStatusTorqueClamped = 1u << 2;

// kOk; kInvalidInput for non-finite values (sent as 0 with the valid bit clear).
// Out-of-range values clamp and set the flag.
Status EncodeFootFtFrame(const FootFtSample& sample, std::array<std::uint8_t, kFootFtFrameLen>* out);
// kParseError for a wrong length. Validity and clamping are in *status_out (may be null).
Status DecodeFootFtFrame(const std::uint8_t* data, std::uint8_t len, FootFtSample* out,
                                 std::uint8_t* status_out);

}  // namespace fw::drivers
