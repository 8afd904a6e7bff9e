// mit_protocol.h: the MIT mini-cheetah impedance protocol as a pure codec (commands, special
// frames, replies), scaled by per-actuator ranges.
#pragma once

#include <array>
#include <cstdint>

#include "hal/can_frame.h"
#include "hal/command_frame.h"
#include "hal/status.h"

namespace fw::drivers {

// Per-actuator scaling. Every field of the frame is a linear unsigned code over [min, max]
// (gains over [0, max]); the firmware on the actuator must use the same numbers.
struct MitRanges {
  double q_min_rad = -12.5;
  double q_max_rad = 12.5;
  double qd_min_radps = -65.0;
  double qd_max_radps = 65.0;
  double kp_max_Nm_per_rad = 500.0;
  double kd_max_Nms_per_rad = 5.0;
  double tau_min_Nm = -18.0;
  double tau_max_Nm = 18.0;
};

// Field widths, bits (command: 16 + 12 + 12 + 12 + 12 = 64; reply: 8 + 16 + 12 + 12 = 48).
inline constexpr int kMitPosBits = 16;
inline constexpr int kMitVelBits = 12;
inline constexpr int kMitGainBits = 12;
inline constexpr int kMitTorqueBits = 12;
inline constexpr std::uint8_t kMitCommandLen = 8;
inline constexpr std::uint8_t kMitReplyLen = 6;
// The position code is clamped to 0xFFFE, one below the range maximum: a command can then never
// start with FF FF, so no command (however saturated) is bit-identical to a special frame
// (FF FF FF FF FF FF FF FC/FD/FE).
inline constexpr std::uint32_t kMitPosMaxCode = 0xFFFE;

enum class MitFrameKind : std::uint8_t { kCommand, kEnterMotorMode, kExitMotorMode, kSetZero };
// Last byte of the special frames (the first seven bytes are 0xFF).
inline constexpr std::uint8_t kMitEnterByte = 0xFC;
inline constexpr std::uint8_t kMitExitByte = 0xFD;
inline constexpr std::uint8_t kMitZeroByte = 0xFE;

using MitPayload = std::array<std::uint8_t, 8>;

// Command layout, big-endian bit fields:
//   byte 0-1: q code 16 | byte 2: qd[11:4] | byte 3: qd[3:0] kp[11:8] | byte 4: kp[7:0] |
//   byte 5: kd[11:4] | byte 6: kd[3:0] tau[11:8] | byte 7: tau[7:0]
// Values are rounded to the nearest code and clamped to the range (position to kMitPosMaxCode).
// Returns kOk, or kInvalidInput for a non-finite field or an empty range; then *out is the
// safe limp command (kp = kd = 0, tau_ff = 0, q and qd at the range middle).
Status EncodeMitCommand(const hal::JointCommand& cmd, const MitRanges& ranges, MitPayload* out);
// One of the three special frames; kCommand gives the limp command (kp = kd = tau = 0).
MitPayload EncodeMitSpecial(MitFrameKind kind, const MitRanges& ranges);

// What an actuator receives: the frame kind and, for kCommand, the decoded values.
struct MitDecodedCommand {
  MitFrameKind kind = MitFrameKind::kCommand;
  hal::JointCommand cmd;
};
// Decodes an 8-byte command or special frame; kParseError for another length.
Status DecodeMitCommand(const std::uint8_t* data, std::uint8_t len, const MitRanges& ranges,
                                MitDecodedCommand* out);

// Reply: byte 0 actuator id | byte 1-2: q code 16 | byte 3: qd[11:4] | byte 4: qd[3:0]
// tau[11:8] | byte 5: tau[7:0]. (The mini-cheetah calls the last field current; here it is the
// joint torque estimate in the torque range.)
struct MitReply {
  std::uint8_t actuator_id = 0;
  double q_rad = 0.0;
  double qd_radps = 0.0;
  double tau_Nm = 0.0;
};
// kInvalidInput for non-finite values (then the payload holds the range-middle codes).
Status EncodeMitReply(const MitReply& reply, const MitRanges& ranges,
                              std::array<std::uint8_t, kMitReplyLen>* out);
// kParseError when len != 6.
Status DecodeMitReply(const std::uint8_t* data, std::uint8_t len, const MitRanges& ranges,
                              MitReply* out);

}  // namespace fw::drivers
