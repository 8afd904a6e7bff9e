// foot_ft_codec.cc: foot force/torque CAN FD frame codec.
#include "drivers/foot_ft_codec.h"

#include <cmath>

#include "drivers/fixed_point.h"

namespace fw::drivers {

Status EncodeFootFtFrame(const FootFtSample& s, std::array<std::uint8_t, kFootFtFrameLen>* out) {
  std::array<std::uint8_t, kFootFtFrameLen>& b = *out;
  bool finite = true;
  for (int i = 0; i < 3; ++i) finite = finite && std::isfinite(s.force_N[i]) && std::isfinite(s.torque_Nm[i]);
  bool force_clamped = false;
  bool torque_clamped = false;
  b[0] = s.sequence;
  PutU16Be(&b[2], s.sample_time_us);
  for (int i = 0; i < 3; ++i) {
    PutI16Be(&b[4 + 2 * i], finite ? ToFixed16(s.force_N[i], kFootFtForceLsb_N, &force_clamped) : 0);
    PutI16Be(&b[10 + 2 * i], finite ? ToFixed16(s.torque_Nm[i], kFootFtTorqueLsb_Nm, &torque_clamped) : 0);
  }
  b[1] = static_cast<std::uint8_t>((finite ? kFootFtStatusValid : 0) |
                                   (force_clamped ? kFootFtStatusForceClamped : 0) |
                                   (torque_clamped ? kFootFtStatusTorqueClamped : 0));
  return finite ? Status::kOk : Status::kInvalidInput;
}

Status DecodeFootFtFrame(const std::uint8_t* d, std::uint8_t len, FootFtSample* out,
                                 std::uint8_t* status_out) {
  if (len != kFootFtFrameLen) return Status::kParseError;
  out->sequence = d[0];
  out->sample_time_us = GetU16Be(&d[2]);
  for (int i = 0; i < 3; ++i) {
    out->force_N[i] = FromFixed16(GetI16Be(&d[4 + 2 * i]), kFootFtForceLsb_N);
    out->torque_Nm[i] = FromFixed16(GetI16Be(&d[10 + 2 * i]), kFootFtTorqueLsb_Nm);
  }
  if (status_out != nullptr) *status_out = d[1];
  return Status::kOk;
}

}  // namespace fw::drivers
