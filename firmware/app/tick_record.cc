// tick_record.cc: encoding and decoding of tick files (little-endian, bit-exact doubles).
#include "firmware/app/tick_record.h"

#include <cstring>

namespace fw::app {
namespace {

constexpr std::array<unsigned char, 8> kMagic = {'F', 'W', 'T', 'I', 'C', 'K', 0, 1};
constexpr std::size_t kFreshnessBytes = 4;
constexpr std::size_t kJointBytes = 3 * 8 + kFreshnessBytes;
constexpr std::size_t kImuBytes = 10 * 8 + kFreshnessBytes;
constexpr std::size_t kFootBytes = 6 * 8 + kFreshnessBytes;
constexpr std::size_t kJointCommandBytes = 5 * 8;

// Sequential little-endian writer into a fixed buffer (the caller sized it).
struct Out {
  unsigned char* p;
  void U8(std::uint8_t v) { *p++ = v; }
  void U16(std::uint16_t v) {
    for (int i = 0; i < 2; ++i) *p++ = static_cast<unsigned char>(v >> (8 * i));
  }
  void U32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) *p++ = static_cast<unsigned char>(v >> (8 * i));
  }
  void U64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) *p++ = static_cast<unsigned char>(v >> (8 * i));
  }
  void I64(std::int64_t v) { U64(static_cast<std::uint64_t>(v)); }
  void F64(double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof(bits));
    U64(bits);
  }
  void Fresh(const hal::Freshness& f) {
    U8(f.valid ? 1 : 0);
    U8(f.stale ? 1 : 0);
    U16(f.missed_cycles);
  }
};

struct In {
  const unsigned char* p;
  bool ok = true;
  std::uint8_t U8() { return *p++; }
  std::uint16_t U16() {
    std::uint16_t v = 0;
    for (int i = 0; i < 2; ++i) v = static_cast<std::uint16_t>(v | (static_cast<std::uint16_t>(*p++) << (8 * i)));
    return v;
  }
  std::uint32_t U32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(*p++) << (8 * i);
    return v;
  }
  std::uint64_t U64() {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(*p++) << (8 * i);
    return v;
  }
  std::int64_t I64() { return static_cast<std::int64_t>(U64()); }
  double F64() {
    const std::uint64_t bits = U64();
    double v = 0.0;
    std::memcpy(&v, &bits, sizeof(v));
    return v;
  }
  void Fresh(hal::Freshness* f) {
    const std::uint8_t valid = U8();
    const std::uint8_t stale = U8();
    ok = ok && valid <= 1 && stale <= 1;
    f->valid = valid != 0;
    f->stale = stale != 0;
    f->missed_cycles = U16();
  }
};

bool HeaderValid(const TickFileHeader& h) {
  const std::uint32_t known = kTickHasSensors | kTickHasCommands;
  return h.contents != 0 && (h.contents & ~known) == 0 && h.num_joints <= hal::kMaxJoints && h.period_ns >= 0;
}

}  // namespace

std::size_t TickRecordBytes(const TickFileHeader& h) {
  std::size_t n = 8 + 8;
  if ((h.contents & kTickHasSensors) != 0) {
    n += 8 + 2 + h.num_joints * kJointBytes + kImuBytes + hal::kNumFeet * kFootBytes;
  }
  if ((h.contents & kTickHasCommands) != 0) n += 4 + 1 + 2 + h.num_joints * kJointCommandBytes;
  return n;
}

// The largest record (kMaxJoints, both contents) must fit the fixed buffers.
static_assert(8 + 8 + 8 + 2 + hal::kMaxJoints * kJointBytes + kImuBytes + hal::kNumFeet * kFootBytes + 4 + 1 + 2 +
                      hal::kMaxJoints * kJointCommandBytes <=
                  4096,
              "tick record buffer too small");

Status TickWriter::Open(const char* path, const TickFileHeader& header) {
  IgnoreStatus(Close(), "the file open before was the caller's to close and check");
  if (!HeaderValid(header)) return Status::kInvalidInput;
  file_ = std::fopen(path, "wb");
  if (file_ == nullptr) return Status::kUnavailable;
  header_ = header;
  failed_ = false;
  records_ = 0;
  buffer_.fill(0);
  Out o{buffer_.data()};
  for (unsigned char c : kMagic) o.U8(c);
  o.U32(kTickRecordVersion);
  o.U32(header.contents);
  o.U32(header.num_joints);
  o.U32(0);
  o.I64(header.period_ns);
  for (char c : header.source) o.U8(static_cast<std::uint8_t>(c));
  for (char c : header.controller) o.U8(static_cast<std::uint8_t>(c));
  header_.source.back() = '\0';
  header_.controller.back() = '\0';
  buffer_[8 + 4 * 4 + 8 + 31] = 0;  // both texts are always NUL-terminated in the file
  buffer_[kTickHeaderBytes - 1] = 0;
  if (std::fwrite(buffer_.data(), 1, kTickHeaderBytes, file_) != kTickHeaderBytes) failed_ = true;
  return failed_ ? Status::kUnavailable : Status::kOk;
}

Status TickWriter::Write(const TickRecord& r) {
  if (file_ == nullptr) return Status::kNotReady;
  const std::uint32_t nj = header_.num_joints;
  const bool sensors = (header_.contents & kTickHasSensors) != 0;
  const bool commands = (header_.contents & kTickHasCommands) != 0;
  if ((sensors && r.sensors.num_joints > nj) || (commands && r.commands.num_joints > nj)) return Status::kInvalidInput;
  Out o{buffer_.data()};
  o.U64(r.tick);
  o.I64(r.t_ns);
  if (sensors) {
    const hal::SensorFrame& s = r.sensors;
    o.I64(s.t_ns);
    o.U16(s.num_joints);
    for (std::size_t i = 0; i < nj; ++i) {
      const hal::JointMeasurement& j = s.joints[i];
      o.F64(j.q_rad);
      o.F64(j.qd_radps);
      o.F64(j.tau_Nm);
      o.Fresh(j.freshness);
    }
    for (double v : s.imu.quat_wxyz) o.F64(v);
    for (double v : s.imu.gyro_radps) o.F64(v);
    for (double v : s.imu.accel_mps2) o.F64(v);
    o.Fresh(s.imu.freshness);
    for (const hal::WrenchMeasurement& w : s.foot_wrench) {
      for (double v : w.force_N) o.F64(v);
      for (double v : w.torque_Nm) o.F64(v);
      o.Fresh(w.freshness);
    }
  }
  if (commands) {
    const hal::CommandFrame& c = r.commands;
    o.U32(static_cast<std::uint32_t>(static_cast<std::int32_t>(r.status)));
    o.U8(c.motors_enabled ? 1 : 0);
    o.U16(c.num_joints);
    for (std::size_t i = 0; i < nj; ++i) {
      const hal::JointCommand& j = c.joints[i];
      o.F64(j.q_rad);
      o.F64(j.qd_radps);
      o.F64(j.kp_Nm_per_rad);
      o.F64(j.kd_Nms_per_rad);
      o.F64(j.tau_ff_Nm);
    }
  }
  const std::size_t n = static_cast<std::size_t>(o.p - buffer_.data());
  if (std::fwrite(buffer_.data(), 1, n, file_) != n) {
    failed_ = true;
    return Status::kUnavailable;
  }
  ++records_;
  return Status::kOk;
}

Status TickWriter::Close() {
  if (file_ == nullptr) return Status::kOk;
  if (std::fclose(file_) != 0) failed_ = true;
  file_ = nullptr;
  return failed_ ? Status::kUnavailable : Status::kOk;
}

Status TickReader::Open(const char* path) {
  Close();
  file_ = std::fopen(path, "rb");
  if (file_ == nullptr) return Status::kUnavailable;
  if (std::fread(buffer_.data(), 1, kTickHeaderBytes, file_) != kTickHeaderBytes ||
      std::memcmp(buffer_.data(), kMagic.data(), kMagic.size()) != 0) {
    Close();
    return Status::kParseError;
  }
  In in{buffer_.data() + kMagic.size()};
  const std::uint32_t version = in.U32();
  TickFileHeader h;
  h.contents = in.U32();
  h.num_joints = in.U32();
  const std::uint32_t reserved = in.U32();
  h.period_ns = in.I64();
  for (char& c : h.source) c = static_cast<char>(in.U8());
  for (char& c : h.controller) c = static_cast<char>(in.U8());
  h.source.back() = '\0';
  h.controller.back() = '\0';
  if (version != kTickRecordVersion || reserved != 0 || !HeaderValid(h)) {
    Close();
    return Status::kParseError;
  }
  header_ = h;
  return Status::kOk;
}

Status TickReader::Next(TickRecord* r) {
  if (file_ == nullptr) return Status::kNotReady;
  const std::size_t n = TickRecordBytes(header_);
  const std::size_t got = std::fread(buffer_.data(), 1, n, file_);
  if (got == 0 && std::feof(file_) != 0) return Status::kNotFound;
  if (got != n) return Status::kParseError;
  In in{buffer_.data()};
  const std::uint32_t nj = header_.num_joints;
  // Joints beyond the stored ones read back as zero; a part the file lacks reads back empty.
  for (std::size_t i = nj; i < hal::kMaxJoints; ++i) {
    r->sensors.joints[i] = hal::JointMeasurement{};
    r->commands.joints[i] = hal::JointCommand{};
  }
  if ((header_.contents & kTickHasSensors) == 0) {
    r->sensors.t_ns = 0;
    r->sensors.num_joints = 0;
  }
  r->status = Status::kOk;
  r->commands.motors_enabled = false;
  r->commands.num_joints = 0;
  r->tick = in.U64();
  r->t_ns = in.I64();
  if ((header_.contents & kTickHasSensors) != 0) {
    hal::SensorFrame& s = r->sensors;
    s.t_ns = in.I64();
    s.num_joints = in.U16();
    if (s.num_joints > nj) return Status::kParseError;
    for (std::size_t i = 0; i < nj; ++i) {
      hal::JointMeasurement& j = s.joints[i];
      j.q_rad = in.F64();
      j.qd_radps = in.F64();
      j.tau_Nm = in.F64();
      in.Fresh(&j.freshness);
    }
    for (double& v : s.imu.quat_wxyz) v = in.F64();
    for (double& v : s.imu.gyro_radps) v = in.F64();
    for (double& v : s.imu.accel_mps2) v = in.F64();
    in.Fresh(&s.imu.freshness);
    for (hal::WrenchMeasurement& w : s.foot_wrench) {
      for (double& v : w.force_N) v = in.F64();
      for (double& v : w.torque_Nm) v = in.F64();
      in.Fresh(&w.freshness);
    }
  }
  if ((header_.contents & kTickHasCommands) != 0) {
    hal::CommandFrame& c = r->commands;
    const std::uint32_t status = in.U32();
    if (status > 0xFFu) return Status::kParseError;  // fw::Status is 8 bits wide
    r->status = static_cast<Status>(status);
    const std::uint8_t enabled = in.U8();
    c.motors_enabled = enabled != 0;
    c.num_joints = in.U16();
    if (enabled > 1 || c.num_joints > nj) return Status::kParseError;
    for (std::size_t i = 0; i < nj; ++i) {
      hal::JointCommand& j = c.joints[i];
      j.q_rad = in.F64();
      j.qd_radps = in.F64();
      j.kp_Nm_per_rad = in.F64();
      j.kd_Nms_per_rad = in.F64();
      j.tau_ff_Nm = in.F64();
    }
  }
  return in.ok ? Status::kOk : Status::kParseError;
}

void TickReader::Close() {
  if (file_ != nullptr) std::fclose(file_);
  file_ = nullptr;
}

}  // namespace fw::app
