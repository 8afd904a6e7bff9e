// tick_record.cc: encoding and decoding of tick files (little-endian, bit-exact doubles).
#include "firmware/app/tick_record.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdarg>
#include <cstring>

namespace fw::app {
namespace {

constexpr std::array<unsigned char, 8> kMagic = {'F', 'W', 'T', 'I', 'C', 'K', 0, 1};
constexpr std::size_t kFreshnessBytes = 4;
constexpr std::size_t kJointBytes = 3 * 8 + kFreshnessBytes;
constexpr std::size_t kImuBytes = 10 * 8 + kFreshnessBytes;
constexpr std::size_t kFootBytes = 6 * 8 + kFreshnessBytes;
constexpr std::size_t kJointCommandBytes = 5 * 8;
constexpr std::size_t kCrcBytes = 4;
constexpr std::size_t kHeaderCrcOffset = 8 + 4 * 3;  // magic, version, contents, num_joints

struct CrcTable {
  std::array<std::uint32_t, 256> v{};
  constexpr CrcTable() {
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      v[i] = c;
    }
  }
};
constexpr CrcTable kCrcTable;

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

constexpr std::uint32_t kKnownContents = kTickHasSensors | kTickHasCommands;

bool HeaderValid(const TickFileHeader& h) {
  return h.contents != 0 && (h.contents & ~kKnownContents) == 0 && h.num_joints <= hal::kMaxJoints &&
         h.period_ns >= kTickMinPeriodNs && h.period_ns <= kTickMaxPeriodNs;
}

// True when v is a fw::Status value (StatusName knows every enumerator).
bool IsStatus(std::uint32_t v) {
  return v <= 0xFFu && std::strcmp(StatusName(static_cast<Status>(v)), "unknown_status") != 0;
}

}  // namespace

std::uint32_t TickCrc32(const unsigned char* data, std::size_t n, std::uint32_t crc) {
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) crc = kCrcTable.v[(crc ^ data[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

std::size_t TickRecordBytes(const TickFileHeader& h) {
  std::size_t n = 8 + 8 + kCrcBytes;
  if ((h.contents & kTickHasSensors) != 0) {
    n += 8 + 2 + h.num_joints * kJointBytes + kImuBytes + hal::kNumFeet * kFootBytes;
  }
  if ((h.contents & kTickHasCommands) != 0) n += 4 + 1 + 2 + h.num_joints * kJointCommandBytes;
  return n;
}

// The largest record (kMaxJoints, both contents) must fit the fixed buffers.
static_assert(8 + 8 + 8 + 2 + hal::kMaxJoints * kJointBytes + kImuBytes + hal::kNumFeet * kFootBytes + 4 + 1 + 2 +
                      hal::kMaxJoints * kJointCommandBytes + kCrcBytes <=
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
  o.U32(0);  // header_crc, filled in below
  o.I64(header.period_ns);
  for (char c : header.source) o.U8(static_cast<std::uint8_t>(c));
  for (char c : header.controller) o.U8(static_cast<std::uint8_t>(c));
  header_.source.back() = '\0';
  header_.controller.back() = '\0';
  buffer_[8 + 4 * 4 + 8 + 31] = 0;  // both texts are always NUL-terminated in the file
  buffer_[kTickHeaderBytes - 1] = 0;
  Out crc{buffer_.data() + kHeaderCrcOffset};
  crc.U32(TickCrc32(buffer_.data(), kTickHeaderBytes));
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
  o.U32(TickCrc32(buffer_.data(), static_cast<std::size_t>(o.p - buffer_.data())));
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

Status TickReader::Fail(const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(error_.data(), error_.size(), fmt, args);
  va_end(args);
  return Status::kParseError;
}

Status TickReader::Open(const char* path) {
  Close();
  error_[0] = '\0';
  records_ = 0;
  file_ = std::fopen(path, "rb");
  if (file_ == nullptr) {
    std::snprintf(error_.data(), error_.size(), "cannot open: %s", std::strerror(errno));
    return Status::kUnavailable;
  }
  struct stat st {};
  if (::fstat(::fileno(file_), &st) == 0 && S_ISDIR(st.st_mode)) {
    Close();
    std::snprintf(error_.data(), error_.size(), "is a directory, not a tick recording");
    return Status::kUnavailable;
  }
  const std::size_t got = std::fread(buffer_.data(), 1, kTickHeaderBytes, file_);
  if (got != kTickHeaderBytes) {
    Close();
    return Fail("%zu bytes, shorter than the %zu-byte header of a tick recording", got, kTickHeaderBytes);
  }
  if (std::memcmp(buffer_.data(), kMagic.data(), kMagic.size()) != 0) {
    Close();
    return Fail("not a tick recording (it does not start with the FWTICK magic)");
  }
  In in{buffer_.data() + kMagic.size()};
  const std::uint32_t version = in.U32();
  TickFileHeader h;
  h.contents = in.U32();
  h.num_joints = in.U32();
  const std::uint32_t stored_crc = in.U32();
  h.period_ns = in.I64();
  for (char& c : h.source) c = static_cast<char>(in.U8());
  for (char& c : h.controller) c = static_cast<char>(in.U8());
  h.source.back() = '\0';
  h.controller.back() = '\0';
  if (version != kTickRecordVersion) {
    Close();
    return Fail("version %u; this build reads version %u (record it again)", version, kTickRecordVersion);
  }
  std::memset(buffer_.data() + kHeaderCrcOffset, 0, kCrcBytes);
  const std::uint32_t crc = TickCrc32(buffer_.data(), kTickHeaderBytes);
  if (crc != stored_crc) {
    Close();
    return Fail("header checksum mismatch (stored %08x, computed %08x): the header is damaged", stored_crc, crc);
  }
  Status bad = Status::kOk;
  if (h.contents == 0 || (h.contents & ~kKnownContents) != 0) {
    bad = Fail("contents 0x%x: must be sensors (0x1), commands (0x2) or both", h.contents);
  } else if (h.num_joints > hal::kMaxJoints) {
    bad = Fail("%u joints; the firmware holds at most %zu", h.num_joints, hal::kMaxJoints);
  } else if (h.period_ns < kTickMinPeriodNs || h.period_ns > kTickMaxPeriodNs) {
    bad = Fail("period_ns %lld outside [%lld, %lld]", static_cast<long long>(h.period_ns),
               static_cast<long long>(kTickMinPeriodNs), static_cast<long long>(kTickMaxPeriodNs));
  }
  if (bad != Status::kOk) {
    Close();
    return bad;
  }
  header_ = h;
  return Status::kOk;
}

Status TickReader::Next(TickRecord* r) {
  if (file_ == nullptr) return Status::kNotReady;
  const std::size_t n = TickRecordBytes(header_);
  const std::size_t got = std::fread(buffer_.data(), 1, n, file_);
  const unsigned long long index = static_cast<unsigned long long>(records_);
  if (got == 0 && std::feof(file_) != 0) return Status::kNotFound;
  if (got != n) return Fail("record %llu: truncated (%zu of %zu bytes)", index, got, n);
  In crc_in{buffer_.data() + n - kCrcBytes};
  if (crc_in.U32() != TickCrc32(buffer_.data(), n - kCrcBytes)) {
    return Fail("record %llu: checksum mismatch (the record is damaged)", index);
  }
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
    if (s.num_joints > nj) return Fail("record %llu: the sensor frame has %u joints, the header %u", index, s.num_joints, nj);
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
    if (!IsStatus(status)) return Fail("record %llu: status %u is not a fw::Status", index, status);
    r->status = static_cast<Status>(status);
    const std::uint8_t enabled = in.U8();
    c.motors_enabled = enabled != 0;
    c.num_joints = in.U16();
    if (enabled > 1) return Fail("record %llu: motors_enabled byte %u is not 0 or 1", index, enabled);
    if (c.num_joints > nj) return Fail("record %llu: the command frame has %u joints, the header %u", index, c.num_joints, nj);
    for (std::size_t i = 0; i < nj; ++i) {
      hal::JointCommand& j = c.joints[i];
      j.q_rad = in.F64();
      j.qd_radps = in.F64();
      j.kp_Nm_per_rad = in.F64();
      j.kd_Nms_per_rad = in.F64();
      j.tau_ff_Nm = in.F64();
    }
  }
  if (!in.ok) return Fail("record %llu: a freshness flag byte is not 0 or 1", index);
  ++records_;
  return Status::kOk;
}

void TickReader::Close() {
  if (file_ != nullptr) std::fclose(file_);
  file_ = nullptr;
}

}  // namespace fw::app
