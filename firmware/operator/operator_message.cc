// operator_message.cc: encoding, framing checks and strict decoding of the operator messages.
#include "firmware/operator/operator_message.h"

#include <cmath>

#include "firmware/operator/wire.h"

namespace fw::op {
namespace {

bool AllZero(const std::uint8_t* p, std::size_t n) {
  std::uint8_t any = 0;
  for (std::size_t i = 0; i < n; ++i) any = static_cast<std::uint8_t>(any | p[i]);
  return any == 0;
}

bool Finite(double v) { return std::isfinite(v); }

// Writes header, payload (already in out + kHeaderBytes) and tag.
void Seal(std::uint8_t type, std::uint64_t seq, std::size_t payload_bytes, const HmacKey& key, std::uint8_t* out,
          std::size_t* n) {
  for (int i = 0; i < 4; ++i) out[i] = kMagic[i];
  out[4] = kProtocolVersion;
  out[5] = type;
  PutU16(out + 6, static_cast<std::uint16_t>(payload_bytes));
  PutU64(out + 8, seq);
  HmacSha256(key, out, kHeaderBytes + payload_bytes, out + kHeaderBytes + payload_bytes);
  *n = kHeaderBytes + payload_bytes + kMacBytes;
}

bool QuaternionUnit(const std::array<double, 4>& q) {
  const double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  return Finite(n2) && std::fabs(std::sqrt(n2) - 1.0) <= 1e-6;
}

}  // namespace

const char* MessageTypeName(MessageType type) {
  switch (type) {
    case MessageType::kHeartbeat: return "heartbeat";
    case MessageType::kStand: return "stand";
    case MessageType::kWalkVelocity: return "walk_velocity";
    case MessageType::kFootsteps: return "footsteps";
    case MessageType::kStop: return "stop";
    case MessageType::kReach: return "reach";
    case MessageType::kReset: return "reset";
    case MessageType::kEstop: return "estop";
    case MessageType::kStatus: return "status";
  }
  return "unknown";
}

bool IsCommandType(std::uint8_t type) { return type >= 1 && type <= 8; }

Status PayloadBytes(std::uint8_t type, std::size_t* bytes) {
  switch (static_cast<MessageType>(type)) {
    case MessageType::kHeartbeat:
    case MessageType::kStand:
    case MessageType::kStop:
    case MessageType::kReset:
    case MessageType::kEstop: *bytes = 0; return Status::kOk;
    case MessageType::kWalkVelocity: *bytes = kWalkVelocityPayloadBytes; return Status::kOk;
    case MessageType::kFootsteps: *bytes = kFootstepsPayloadBytes; return Status::kOk;
    case MessageType::kReach: *bytes = kReachPayloadBytes; return Status::kOk;
    case MessageType::kStatus: *bytes = kStatusPayloadBytes; return Status::kOk;
  }
  return Status::kInvalidInput;
}

const char* RejectReasonName(RejectReason reason) {
  switch (reason) {
    case RejectReason::kNone: return "none";
    case RejectReason::kTooShort: return "too_short";
    case RejectReason::kTooLong: return "too_long";
    case RejectReason::kBadMagic: return "bad_magic";
    case RejectReason::kBadVersion: return "bad_version";
    case RejectReason::kBadType: return "bad_type";
    case RejectReason::kBadLength: return "bad_length";
    case RejectReason::kBadMac: return "bad_mac";
    case RejectReason::kOldSequence: return "old_sequence";
    case RejectReason::kBadValue: return "bad_value";
    case RejectReason::kWrongPeer: return "wrong_peer";
    case RejectReason::kCount: break;
  }
  return "unknown";
}

RejectReason VerifyFrame(const std::uint8_t* data, std::size_t n, const HmacKey& key, Frame* frame) {
  if (data == nullptr || n < kHeaderBytes + kMacBytes) return RejectReason::kTooShort;
  if (n > kMaxMessageBytes) return RejectReason::kTooLong;
  for (int i = 0; i < 4; ++i) {
    if (data[i] != kMagic[i]) return RejectReason::kBadMagic;
  }
  if (data[4] != kProtocolVersion) return RejectReason::kBadVersion;
  std::size_t expected = 0;
  if (PayloadBytes(data[5], &expected) != Status::kOk) return RejectReason::kBadType;
  if (GetU16(data + 6) != expected || n != kHeaderBytes + expected + kMacBytes) return RejectReason::kBadLength;
  if (!key.set()) return RejectReason::kBadMac;
  std::array<std::uint8_t, kMacBytes> tag{};
  HmacSha256(key, data, kHeaderBytes + expected, tag.data());
  if (!TagsEqual(tag.data(), data + kHeaderBytes + expected)) return RejectReason::kBadMac;
  frame->type = data[5];
  frame->seq = GetU64(data + 8);
  frame->payload = data + kHeaderBytes;
  frame->payload_bytes = expected;
  return RejectReason::kNone;
}

RejectReason DecodeCommand(const Frame& frame, Command* out) {
  if (!IsCommandType(frame.type)) return RejectReason::kBadType;
  *out = Command{};
  out->type = static_cast<MessageType>(frame.type);
  out->seq = frame.seq;
  const std::uint8_t* p = frame.payload;
  switch (out->type) {
    case MessageType::kWalkVelocity: {
      out->vx_mps = GetF64(p);
      out->vy_mps = GetF64(p + 8);
      out->wz_radps = GetF64(p + 16);
      out->step_time_s = GetF64(p + 24);
      out->distance_m = GetF64(p + 32);
      const bool ok = Finite(out->vx_mps) && Finite(out->vy_mps) && Finite(out->wz_radps) &&
                      Finite(out->step_time_s) && Finite(out->distance_m) && out->step_time_s >= 0.0 &&
                      out->distance_m >= 0.0;
      return ok ? RejectReason::kNone : RejectReason::kBadValue;
    }
    case MessageType::kFootsteps: {
      out->num_steps = p[0];
      if (out->num_steps == 0 || out->num_steps > kMaxWireFootsteps || !AllZero(p + 1, 7)) return RejectReason::kBadValue;
      for (std::size_t i = 0; i < kMaxWireFootsteps; ++i) {
        const std::uint8_t* s = p + 8 + i * kWireFootstepBytes;
        if (i >= out->num_steps) {
          if (!AllZero(s, kWireFootstepBytes)) return RejectReason::kBadValue;
          continue;
        }
        WireFootstep& w = out->steps[i];
        w.x_m = GetF64(s);
        w.y_m = GetF64(s + 8);
        w.z_m = GetF64(s + 16);
        w.yaw_rad = GetF64(s + 24);
        w.side = s[32];
        w.duration_s = GetF64(s + 40);
        if (!Finite(w.x_m) || !Finite(w.y_m) || !Finite(w.z_m) || !Finite(w.yaw_rad) || !Finite(w.duration_s) ||
            w.duration_s < 0.0 || w.side > 1 || !AllZero(s + 33, 7)) {
          return RejectReason::kBadValue;
        }
      }
      return RejectReason::kNone;
    }
    case MessageType::kReach: {
      ReachTarget& r = out->reach;
      r.hand = p[0];
      if (r.hand > 1 || p[1] > 1 || !AllZero(p + 2, 6)) return RejectReason::kBadValue;
      r.track_orientation = p[1] == 1;
      for (int i = 0; i < 3; ++i) r.pos_m[i] = GetF64(p + 8 + 8 * i);
      for (int i = 0; i < 4; ++i) r.quat_wxyz[i] = GetF64(p + 32 + 8 * i);
      r.duration_s = GetF64(p + 64);
      const bool ok = Finite(r.pos_m[0]) && Finite(r.pos_m[1]) && Finite(r.pos_m[2]) && QuaternionUnit(r.quat_wxyz) &&
                      Finite(r.duration_s);
      return ok ? RejectReason::kNone : RejectReason::kBadValue;
    }
    default: return RejectReason::kNone;  // payload-free commands
  }
}

RejectReason DecodeStatus(const Frame& frame, StatusReport* out) {
  if (frame.type != static_cast<std::uint8_t>(MessageType::kStatus)) return RejectReason::kBadType;
  const std::uint8_t* p = frame.payload;
  *out = StatusReport{};
  out->cycle = GetU64(p);
  out->t_ns = static_cast<std::int64_t>(GetU64(p + 8));
  out->last_command_seq = GetU64(p + 16);
  out->controller_mode = p[24];
  out->behaviour = p[25];
  out->startup = p[26];
  out->channel_state = p[27];
  out->stop_reason = p[28];
  out->trip_reason = p[29];
  out->walk_mode = p[30];
  out->last_command_type = p[31];
  out->last_command_result = p[32];
  out->last_command_status = p[33];
  if (p[34] > 1 || p[35] != 0) return RejectReason::kBadValue;
  out->estimate_valid = p[34] == 1;
  out->saturated = GetU32(p + 36);
  for (int i = 0; i < 3; ++i) out->pelvis_pos_m[i] = GetF64(p + 40 + 8 * i);
  for (int i = 0; i < 3; ++i) out->pelvis_vel_mps[i] = GetF64(p + 64 + 8 * i);
  out->accepted = GetU32(p + 88);
  if (GetU32(p + 92) != 0) return RejectReason::kBadValue;
  for (std::size_t i = 0; i < kNumCounterSlots; ++i) out->counters[i] = GetU32(p + 96 + 4 * i);
  return RejectReason::kNone;  // reals may be NaN (no estimate yet): the operator's display shows them
}

Status EncodeCommand(const Command& c, const HmacKey& key, std::uint8_t* out, std::size_t cap, std::size_t* n) {
  const auto type = static_cast<std::uint8_t>(c.type);
  std::size_t bytes = 0;
  if (!IsCommandType(type) || PayloadBytes(type, &bytes) != Status::kOk || !key.set()) return Status::kInvalidInput;
  if (out == nullptr || n == nullptr || cap < kHeaderBytes + bytes + kMacBytes) return Status::kCapacityExceeded;
  std::uint8_t* p = out + kHeaderBytes;
  for (std::size_t i = 0; i < bytes; ++i) p[i] = 0;
  switch (c.type) {
    case MessageType::kWalkVelocity:
      PutF64(p, c.vx_mps);
      PutF64(p + 8, c.vy_mps);
      PutF64(p + 16, c.wz_radps);
      PutF64(p + 24, c.step_time_s);
      PutF64(p + 32, c.distance_m);
      break;
    case MessageType::kFootsteps:
      if (c.num_steps == 0 || c.num_steps > kMaxWireFootsteps) return Status::kInvalidInput;
      p[0] = c.num_steps;
      for (std::size_t i = 0; i < c.num_steps; ++i) {
        std::uint8_t* s = p + 8 + i * kWireFootstepBytes;
        const WireFootstep& w = c.steps[i];
        if (w.side > 1) return Status::kInvalidInput;
        PutF64(s, w.x_m);
        PutF64(s + 8, w.y_m);
        PutF64(s + 16, w.z_m);
        PutF64(s + 24, w.yaw_rad);
        s[32] = w.side;
        PutF64(s + 40, w.duration_s);
      }
      break;
    case MessageType::kReach:
      if (c.reach.hand > 1) return Status::kInvalidInput;
      p[0] = c.reach.hand;
      p[1] = c.reach.track_orientation ? 1 : 0;
      for (int i = 0; i < 3; ++i) PutF64(p + 8 + 8 * i, c.reach.pos_m[i]);
      for (int i = 0; i < 4; ++i) PutF64(p + 32 + 8 * i, c.reach.quat_wxyz[i]);
      PutF64(p + 64, c.reach.duration_s);
      break;
    default: break;
  }
  // The encoder refuses what the decoder would (a value check on the encoded bytes).
  Frame f{type, c.seq, p, bytes};
  Command check;
  if (DecodeCommand(f, &check) != RejectReason::kNone) return Status::kInvalidInput;
  Seal(type, c.seq, bytes, key, out, n);
  return Status::kOk;
}

Status EncodeStatus(const StatusReport& s, std::uint64_t seq, const HmacKey& key, std::uint8_t* out, std::size_t cap,
                    std::size_t* n) {
  if (!key.set()) return Status::kInvalidInput;
  if (out == nullptr || n == nullptr || cap < kHeaderBytes + kStatusPayloadBytes + kMacBytes) {
    return Status::kCapacityExceeded;
  }
  std::uint8_t* p = out + kHeaderBytes;
  for (std::size_t i = 0; i < kStatusPayloadBytes; ++i) p[i] = 0;
  PutU64(p, s.cycle);
  PutU64(p + 8, static_cast<std::uint64_t>(s.t_ns));
  PutU64(p + 16, s.last_command_seq);
  p[24] = s.controller_mode;
  p[25] = s.behaviour;
  p[26] = s.startup;
  p[27] = s.channel_state;
  p[28] = s.stop_reason;
  p[29] = s.trip_reason;
  p[30] = s.walk_mode;
  p[31] = s.last_command_type;
  p[32] = s.last_command_result;
  p[33] = s.last_command_status;
  p[34] = s.estimate_valid ? 1 : 0;
  PutU32(p + 36, s.saturated);
  for (int i = 0; i < 3; ++i) PutF64(p + 40 + 8 * i, s.pelvis_pos_m[i]);
  for (int i = 0; i < 3; ++i) PutF64(p + 64 + 8 * i, s.pelvis_vel_mps[i]);
  PutU32(p + 88, s.accepted);
  for (std::size_t i = 0; i < kNumCounterSlots; ++i) PutU32(p + 96 + 4 * i, s.counters[i]);
  Seal(static_cast<std::uint8_t>(MessageType::kStatus), seq, kStatusPayloadBytes, key, out, n);
  return Status::kOk;
}

}  // namespace fw::op
