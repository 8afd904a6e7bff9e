// operator_message.h: the operator channel's versioned binary messages (commands to the robot,
// status from it): fixed layouts, explicit little-endian encoding, a 64-bit sequence number and
// an HMAC-SHA256 tag over everything before it (layout tables in firmware/operator/README.md).
//
//   Command c;  c.type = MessageType::kWalkVelocity;  c.seq = 7;  c.velocity.vx_mps = 0.3;
//   std::array<std::uint8_t, kMaxMessageBytes> buf;  std::size_t n = 0;
//   EncodeCommand(c, key, buf.data(), buf.size(), &n);                 // sender
//   Frame f;  if (VerifyFrame(buf.data(), n, key, &f) == RejectReason::kNone)   // receiver:
//     DecodeCommand(f, &c);                                                     // framing, MAC, values
//
// Frame: magic "FWOP" (4 bytes), version u8 (= kProtocolVersion), type u8, payload length u16,
// sequence u64, payload (its length fixed by the type), tag (32 bytes) =
// HMAC-SHA256(key, bytes before the tag). All integers little-endian, reals IEEE-754 binary64.
// Decoding is strict: unknown types, a payload length other than the type's, non-finite reals,
// out-of-range enums or flags and non-zero padding are rejected (RejectReason says which).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/operator/hmac_sha256.h"
#include "hal/status.h"

namespace fw::op {

inline constexpr std::uint8_t kMagic[4] = {'F', 'W', 'O', 'P'};
inline constexpr std::uint8_t kProtocolVersion = 1;
inline constexpr std::size_t kHeaderBytes = 16;  // magic, version, type, payload length, sequence

enum class MessageType : std::uint8_t {
  kHeartbeat = 1,     // no payload: keeps the link alive
  kStand = 2,         // stand (walking: as stop)
  kWalkVelocity = 3,  // walk with a velocity (walking::VelocityCommand) and optional distance
  kFootsteps = 4,     // walk a footstep list (up to kMaxWireFootsteps)
  kStop = 5,          // walking: finish the step and stand; manipulation: hold the hands here
  kReach = 6,         // manipulation: one hand to a palm pose
  kReset = 7,         // explicit reset after a safety stop (releases the e-stop latch)
  kEstop = 8,         // emergency stop: damping at once, latched until reset
  kStatus = 64,       // robot -> operator: StatusReport
};
// Lower-case name ("walk_velocity"); "unknown" for other values.
const char* MessageTypeName(MessageType type);
bool IsCommandType(std::uint8_t type);

inline constexpr std::size_t kMaxWireFootsteps = 16;
inline constexpr std::size_t kWireFootstepBytes = 48;
inline constexpr std::size_t kNumCounterSlots = 16;  // status counters (RejectReason, then refusals)

// Payload bytes of each type (fixed); 0 for payload-free types and unknown ones.
inline constexpr std::size_t kWalkVelocityPayloadBytes = 40;
inline constexpr std::size_t kFootstepsPayloadBytes = 8 + kMaxWireFootsteps * kWireFootstepBytes;  // 776
inline constexpr std::size_t kReachPayloadBytes = 72;
inline constexpr std::size_t kStatusPayloadBytes = 96 + 4 * kNumCounterSlots;  // 160
inline constexpr std::size_t kMaxPayloadBytes = kFootstepsPayloadBytes;
inline constexpr std::size_t kMaxMessageBytes = kHeaderBytes + kMaxPayloadBytes + kMacBytes;  // 824
// kOk and *bytes for a known type; kInvalidInput otherwise.
Status PayloadBytes(std::uint8_t type, std::size_t* bytes);

// One footstep of a kFootsteps command: sole centre (world, m), heading (rad), side (0 left,
// 1 right) and step time to its touchdown (s; 0: the default).
struct WireFootstep {
  double x_m = 0.0, y_m = 0.0, z_m = 0.0, yaw_rad = 0.0;
  std::uint8_t side = 0;
  double duration_s = 0.0;
};

// kReach: hand 0 left / 1 right; palm position (world, m), orientation as a unit quaternion
// (w, x, y, z; |q| within 1e-6 of 1); duration_s <= 0: the shortest within the limits.
struct ReachTarget {
  std::uint8_t hand = 0;
  bool track_orientation = false;
  std::array<double, 3> pos_m{};
  std::array<double, 4> quat_wxyz{1.0, 0.0, 0.0, 0.0};
  double duration_s = 0.0;
};

struct Command {
  MessageType type = MessageType::kHeartbeat;
  std::uint64_t seq = 0;
  // kWalkVelocity: forward, left, turn (rad/s), step time (s, 0: default), distance (m, 0: none).
  double vx_mps = 0.0, vy_mps = 0.0, wz_radps = 0.0, step_time_s = 0.0, distance_m = 0.0;
  // kFootsteps.
  std::uint8_t num_steps = 0;
  std::array<WireFootstep, kMaxWireFootsteps> steps{};
  // kReach.
  ReachTarget reach;
};

// What the robot reports, every status period (firmware/operator/operator_channel.h fills it;
// the enums are documented there: codes kept for ever, new ones at the end).
struct StatusReport {
  std::uint64_t cycle = 0;
  std::int64_t t_ns = 0;                 // controller time
  std::uint64_t last_command_seq = 0;    // sequence of the last authenticated command except heartbeats
  std::uint8_t controller_mode = 0;      // controller::ControllerMode
  std::uint8_t behaviour = 0;            // controller::BehaviourKind
  std::uint8_t startup = 0;              // app::StartupState
  std::uint8_t channel_state = 0;        // op::ChannelState
  std::uint8_t stop_reason = 0;          // op::StopReason (why motion is locked)
  std::uint8_t trip_reason = 0;          // app::TripReason of the safety monitor
  std::uint8_t walk_mode = 0;            // walking::WalkMode
  std::uint8_t last_command_type = 0;    // MessageType (of last_command_seq)
  std::uint8_t last_command_result = 0;  // op::CommandResult
  std::uint8_t last_command_status = 0;  // fw::Status of the behaviour's check
  bool estimate_valid = false;
  std::uint32_t saturated = 0;           // walking::SaturationFlag bits of the last walk command
  std::array<double, 3> pelvis_pos_m{};  // estimate, world
  std::array<double, 3> pelvis_vel_mps{};
  std::uint32_t accepted = 0;            // commands acted on (heartbeats included)
  // [0, kNumRejectReasons): RejectReason counts; then CommandResult refusal counts (see
  // operator_channel.h, kRefusalSlot0).
  std::array<std::uint32_t, kNumCounterSlots> counters{};
};

// Why a received datagram was dropped (nothing in it was acted on). Codes kept for ever.
enum class RejectReason : std::uint8_t {
  kNone = 0,
  kTooShort,     // shorter than header + tag
  kTooLong,      // longer than kMaxMessageBytes
  kBadMagic,
  kBadVersion,
  kBadType,      // unknown type, or a status where a command is expected (and the reverse)
  kBadLength,    // payload length field not the type's, or datagram length not header + payload + tag
  kBadMac,
  kOldSequence,  // sequence not above the last accepted one (replayed or reordered)
  kBadValue,     // authenticated, but a value is non-finite, out of range or padding is set
  kWrongPeer,    // from an address other than the configured operator (counted by the link)
  kCount
};
inline constexpr std::size_t kNumRejectReasons = static_cast<std::size_t>(RejectReason::kCount);
static_assert(kNumRejectReasons <= kNumCounterSlots);
const char* RejectReasonName(RejectReason reason);

// A datagram whose framing and tag are good (payload points into the datagram).
struct Frame {
  std::uint8_t type = 0;
  std::uint64_t seq = 0;
  const std::uint8_t* payload = nullptr;
  std::size_t payload_bytes = 0;
};

// Checks length, magic, version, type, payload length and the tag (constant-time compare), in
// that order; kNone and *frame, or the first failing reason. An unset key rejects as kBadMac.
RejectReason VerifyFrame(const std::uint8_t* data, std::size_t n, const HmacKey& key, Frame* frame);

// Values of a verified command frame: kNone and *out (type and seq from the frame); kBadType for
// a non-command; kBadValue (out partly written).
RejectReason DecodeCommand(const Frame& frame, Command* out);
RejectReason DecodeStatus(const Frame& frame, StatusReport* out);

// Encoders: kOk and *n bytes written to out; kInvalidInput for a type without a command layout
// or non-finite/out-of-range values (the encoder refuses what the decoder would);
// kCapacityExceeded when cap is too small.
Status EncodeCommand(const Command& command, const HmacKey& key, std::uint8_t* out, std::size_t cap, std::size_t* n);
Status EncodeStatus(const StatusReport& status, std::uint64_t seq, const HmacKey& key, std::uint8_t* out,
                    std::size_t cap, std::size_t* n);

}  // namespace fw::op
