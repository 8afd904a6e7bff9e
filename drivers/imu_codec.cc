// imu_codec.cc: IMU CAN FD frame codec.
#include "drivers/imu_codec.h"

#include <cmath>

#include "drivers/fixed_point.h"

namespace fw::drivers {

Status EncodeImuFrame(const ImuSample& s, std::array<std::uint8_t, kImuFrameLen>* out) {
  std::array<std::uint8_t, kImuFrameLen>& b = *out;
  bool quat_bad = false;
  for (double v : s.quat_wxyz) quat_bad = quat_bad || !std::isfinite(v);
  bool gyro_clamped = false;
  bool accel_clamped = false;
  bool nonfinite = quat_bad;
  b[0] = s.sequence;
  PutU16Be(&b[2], s.sample_time_us);
  for (int i = 0; i < 4; ++i) {
    bool clamped = false;
    const double v = quat_bad ? (i == 0 ? 1.0 : 0.0) : s.quat_wxyz[i];
    PutI16Be(&b[4 + 2 * i], ToFixed16(v, kImuQuatLsb, &clamped));
  }
  for (int i = 0; i < 3; ++i) {
    nonfinite = nonfinite || !std::isfinite(s.gyro_radps[i]) || !std::isfinite(s.accel_mps2[i]);
    PutI16Be(&b[12 + 2 * i], ToFixed16(s.gyro_radps[i], kImuGyroLsb_radps, &gyro_clamped));
    PutI16Be(&b[18 + 2 * i], ToFixed16(s.accel_mps2[i], kImuAccelLsb_mps2, &accel_clamped));
  }
  b[1] = static_cast<std::uint8_t>((s.orientation_valid && !quat_bad ? kImuStatusOrientationValid : 0) |
                                   (gyro_clamped ? kImuStatusGyroClamped : 0) |
                                   (accel_clamped ? kImuStatusAccelClamped : 0));
  return nonfinite ? Status::kInvalidInput : Status::kOk;
}

Status DecodeImuFrame(const std::uint8_t* d, std::uint8_t len, ImuSample* out,
                              std::uint8_t* status_out) {
  if (len != kImuFrameLen) return Status::kParseError;
  std::array<double, 4> q{};
  double norm2 = 0.0;
  for (int i = 0; i < 4; ++i) {
    q[i] = FromFixed16(GetI16Be(&d[4 + 2 * i]), kImuQuatLsb);
    norm2 += q[i] * q[i];
  }
  const double norm = std::sqrt(norm2);
  if (!(norm >= 0.99 && norm <= 1.01)) return Status::kParseError;
  out->sequence = d[0];
  out->sample_time_us = GetU16Be(&d[2]);
  out->orientation_valid = (d[1] & kImuStatusOrientationValid) != 0;
  for (int i = 0; i < 4; ++i) out->quat_wxyz[i] = q[i] / norm;
  for (int i = 0; i < 3; ++i) {
    out->gyro_radps[i] = FromFixed16(GetI16Be(&d[12 + 2 * i]), kImuGyroLsb_radps);
    out->accel_mps2[i] = FromFixed16(GetI16Be(&d[18 + 2 * i]), kImuAccelLsb_mps2);
  }
  if (status_out != nullptr) *status_out = d[1];
  return Status::kOk;
}

}  // namespace fw::drivers
