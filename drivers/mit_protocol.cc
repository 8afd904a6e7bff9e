// mit_protocol.cc: MIT mini-cheetah impedance protocol codec.
#include "drivers/mit_protocol.h"

#include <cmath>

#include "drivers/fixed_point.h"

namespace fw::drivers {
namespace {

constexpr std::uint32_t kMax12 = 0xFFF;

bool RangesValid(const MitRanges& r) {
  return r.q_max_rad > r.q_min_rad && r.qd_max_radps > r.qd_min_radps && r.kp_max_Nm_per_rad > 0.0 &&
         r.kd_max_Nms_per_rad > 0.0 && r.tau_max_Nm > r.tau_min_Nm;
}

MitPayload Pack(std::uint32_t q, std::uint32_t qd, std::uint32_t kp, std::uint32_t kd, std::uint32_t tau) {
  MitPayload b{};
  b[0] = static_cast<std::uint8_t>(q >> 8);
  b[1] = static_cast<std::uint8_t>(q & 0xFF);
  b[2] = static_cast<std::uint8_t>(qd >> 4);
  b[3] = static_cast<std::uint8_t>(((qd & 0xF) << 4) | (kp >> 8));
  b[4] = static_cast<std::uint8_t>(kp & 0xFF);
  b[5] = static_cast<std::uint8_t>(kd >> 4);
  b[6] = static_cast<std::uint8_t>(((kd & 0xF) << 4) | (tau >> 8));
  b[7] = static_cast<std::uint8_t>(tau & 0xFF);
  return b;
}

MitPayload Limp(const MitRanges& r) {
  const double q_mid = 0.5 * (r.q_min_rad + r.q_max_rad);
  const double qd_mid = 0.5 * (r.qd_min_radps + r.qd_max_radps);
  const double zero_tau = std::fmin(std::fmax(0.0, r.tau_min_Nm), r.tau_max_Nm);
  return Pack(FloatToUint(q_mid, r.q_min_rad, r.q_max_rad, kMitPosBits, kMitPosMaxCode),
              FloatToUint(qd_mid, r.qd_min_radps, r.qd_max_radps, kMitVelBits, kMax12), 0, 0,
              FloatToUint(zero_tau, r.tau_min_Nm, r.tau_max_Nm, kMitTorqueBits, kMax12));
}

}  // namespace

Status EncodeMitCommand(const hal::JointCommand& c, const MitRanges& r, MitPayload* out) {
  const bool finite = std::isfinite(c.q_rad) && std::isfinite(c.qd_radps) &&
                      std::isfinite(c.kp_Nm_per_rad) && std::isfinite(c.kd_Nms_per_rad) &&
                      std::isfinite(c.tau_ff_Nm);
  if (!finite || !RangesValid(r)) {
    *out = RangesValid(r) ? Limp(r) : Pack(0x7FFF, 0x7FF, 0, 0, 0x7FF);
    return Status::kInvalidInput;
  }
  *out = Pack(FloatToUint(c.q_rad, r.q_min_rad, r.q_max_rad, kMitPosBits, kMitPosMaxCode),
              FloatToUint(c.qd_radps, r.qd_min_radps, r.qd_max_radps, kMitVelBits, kMax12),
              FloatToUint(c.kp_Nm_per_rad, 0.0, r.kp_max_Nm_per_rad, kMitGainBits, kMax12),
              FloatToUint(c.kd_Nms_per_rad, 0.0, r.kd_max_Nms_per_rad, kMitGainBits, kMax12),
              FloatToUint(c.tau_ff_Nm, r.tau_min_Nm, r.tau_max_Nm, kMitTorqueBits, kMax12));
  return Status::kOk;
}

MitPayload EncodeMitSpecial(MitFrameKind kind, const MitRanges& ranges) {
  MitPayload b;
  b.fill(0xFF);
  switch (kind) {
    case MitFrameKind::kEnterMotorMode: b[7] = kMitEnterByte; return b;
    case MitFrameKind::kExitMotorMode: b[7] = kMitExitByte; return b;
    case MitFrameKind::kSetZero: b[7] = kMitZeroByte; return b;
    case MitFrameKind::kCommand: break;
  }
  return Limp(ranges);
}

Status DecodeMitCommand(const std::uint8_t* d, std::uint8_t len, const MitRanges& r,
                                MitDecodedCommand* out) {
  if (len != kMitCommandLen) return Status::kParseError;
  bool special = true;
  for (int i = 0; i < 7; ++i) special = special && d[i] == 0xFF;
  if (special && d[7] >= kMitEnterByte && d[7] <= kMitZeroByte) {
    out->kind = d[7] == kMitEnterByte   ? MitFrameKind::kEnterMotorMode
                : d[7] == kMitExitByte ? MitFrameKind::kExitMotorMode
                                       : MitFrameKind::kSetZero;
    out->cmd = hal::JointCommand{};
    return Status::kOk;
  }
  const std::uint32_t q = (static_cast<std::uint32_t>(d[0]) << 8) | d[1];
  const std::uint32_t qd = (static_cast<std::uint32_t>(d[2]) << 4) | (d[3] >> 4);
  const std::uint32_t kp = (static_cast<std::uint32_t>(d[3] & 0xF) << 8) | d[4];
  const std::uint32_t kd = (static_cast<std::uint32_t>(d[5]) << 4) | (d[6] >> 4);
  const std::uint32_t tau = (static_cast<std::uint32_t>(d[6] & 0xF) << 8) | d[7];
  out->kind = MitFrameKind::kCommand;
  out->cmd.q_rad = UintToFloat(q, r.q_min_rad, r.q_max_rad, kMitPosBits);
  out->cmd.qd_radps = UintToFloat(qd, r.qd_min_radps, r.qd_max_radps, kMitVelBits);
  out->cmd.kp_Nm_per_rad = UintToFloat(kp, 0.0, r.kp_max_Nm_per_rad, kMitGainBits);
  out->cmd.kd_Nms_per_rad = UintToFloat(kd, 0.0, r.kd_max_Nms_per_rad, kMitGainBits);
  out->cmd.tau_ff_Nm = UintToFloat(tau, r.tau_min_Nm, r.tau_max_Nm, kMitTorqueBits);
  return Status::kOk;
}

Status EncodeMitReply(const MitReply& m, const MitRanges& r,
                              std::array<std::uint8_t, kMitReplyLen>* out) {
  const bool finite = std::isfinite(m.q_rad) && std::isfinite(m.qd_radps) && std::isfinite(m.tau_Nm);
  const double q = finite ? m.q_rad : 0.5 * (r.q_min_rad + r.q_max_rad);
  const double qd = finite ? m.qd_radps : 0.5 * (r.qd_min_radps + r.qd_max_radps);
  const double tau = finite ? m.tau_Nm : 0.5 * (r.tau_min_Nm + r.tau_max_Nm);
  const std::uint32_t qc = FloatToUint(q, r.q_min_rad, r.q_max_rad, kMitPosBits, 0xFFFF);
  const std::uint32_t vc = FloatToUint(qd, r.qd_min_radps, r.qd_max_radps, kMitVelBits, kMax12);
  const std::uint32_t tc = FloatToUint(tau, r.tau_min_Nm, r.tau_max_Nm, kMitTorqueBits, kMax12);
  std::array<std::uint8_t, kMitReplyLen>& b = *out;
  b[0] = m.actuator_id;
  b[1] = static_cast<std::uint8_t>(qc >> 8);
  b[2] = static_cast<std::uint8_t>(qc & 0xFF);
  b[3] = static_cast<std::uint8_t>(vc >> 4);
  b[4] = static_cast<std::uint8_t>(((vc & 0xF) << 4) | (tc >> 8));
  b[5] = static_cast<std::uint8_t>(tc & 0xFF);
  return finite ? Status::kOk : Status::kInvalidInput;
}

Status DecodeMitReply(const std::uint8_t* d, std::uint8_t len, const MitRanges& r, MitReply* out) {
  if (len != kMitReplyLen) return Status::kParseError;
  const std::uint32_t q = (static_cast<std::uint32_t>(d[1]) << 8) | d[2];
  const std::uint32_t qd = (static_cast<std::uint32_t>(d[3]) << 4) | (d[4] >> 4);
  const std::uint32_t tau = (static_cast<std::uint32_t>(d[4] & 0xF) << 8) | d[5];
  out->actuator_id = d[0];
  out->q_rad = UintToFloat(q, r.q_min_rad, r.q_max_rad, kMitPosBits);
  out->qd_radps = UintToFloat(qd, r.qd_min_radps, r.qd_max_radps, kMitVelBits);
  out->tau_Nm = UintToFloat(tau, r.tau_min_Nm, r.tau_max_Nm, kMitTorqueBits);
  return Status::kOk;
}

}  // namespace fw::drivers
