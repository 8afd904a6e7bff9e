// tick_record_test.cc: the tick file codec: bit-exact round trip of every field (signed zeros,
// NaN payloads, subnormals, infinities), the documented byte layout, header and record
// validation, truncation and the clean end of file.
#include "firmware/app/tick_record.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "gtest/gtest.h"

namespace {

using fw::Status;
using fw::app::TickFileHeader;
using fw::app::TickReader;
using fw::app::TickRecord;
using fw::app::TickWriter;

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "tick_record_" + name; }

std::uint64_t Bits(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof(b));
  return b;
}

double FromBits(std::uint64_t b) {
  double v = 0;
  std::memcpy(&v, &b, sizeof(v));
  return v;
}

// Values whose bits a text format would lose.
double Special(std::mt19937_64& rng) {
  static const double kSpecial[] = {0.0, -0.0, std::numeric_limits<double>::denorm_min(),
                                    -std::numeric_limits<double>::infinity(), 1e308, FromBits(0x7ff8dead00000001ull),
                                    FromBits(0x000fffffffffffffull)};
  if (rng() % 4 == 0) return kSpecial[rng() % 7];
  return FromBits(rng() & 0x7fefffffffffffffull) * ((rng() & 1) ? 1 : -1);
}

void Fill(std::mt19937_64& rng, std::uint16_t nj, TickRecord* r) {
  r->tick = rng();
  r->t_ns = static_cast<std::int64_t>(rng() >> 1);
  r->sensors.t_ns = -static_cast<std::int64_t>(rng() >> 2);
  r->sensors.num_joints = nj;
  for (std::size_t i = 0; i < nj; ++i) {
    auto& j = r->sensors.joints[i];
    j.q_rad = Special(rng);
    j.qd_radps = Special(rng);
    j.tau_Nm = Special(rng);
    j.freshness = {(rng() & 1) != 0, (rng() & 1) != 0, static_cast<std::uint16_t>(rng())};
  }
  for (double& v : r->sensors.imu.quat_wxyz) v = Special(rng);
  for (double& v : r->sensors.imu.gyro_radps) v = Special(rng);
  for (double& v : r->sensors.imu.accel_mps2) v = Special(rng);
  r->sensors.imu.freshness = {true, false, 3};
  for (auto& w : r->sensors.foot_wrench) {
    for (double& v : w.force_N) v = Special(rng);
    for (double& v : w.torque_Nm) v = Special(rng);
    w.freshness = {(rng() & 1) != 0, true, static_cast<std::uint16_t>(rng())};
  }
  r->status = static_cast<Status>(rng() % 16);
  r->commands.motors_enabled = (rng() & 1) != 0;
  r->commands.num_joints = nj;
  for (std::size_t i = 0; i < nj; ++i) {
    auto& c = r->commands.joints[i];
    c = {Special(rng), Special(rng), Special(rng), Special(rng), Special(rng)};
  }
}

bool SameBits(double a, double b) { return Bits(a) == Bits(b); }

void ExpectSame(const TickRecord& a, const TickRecord& b) {
  EXPECT_EQ(a.tick, b.tick);
  EXPECT_EQ(a.t_ns, b.t_ns);
  EXPECT_EQ(a.sensors.t_ns, b.sensors.t_ns);
  ASSERT_EQ(a.sensors.num_joints, b.sensors.num_joints);
  for (std::size_t i = 0; i < a.sensors.num_joints; ++i) {
    const auto &x = a.sensors.joints[i], &y = b.sensors.joints[i];
    EXPECT_TRUE(SameBits(x.q_rad, y.q_rad) && SameBits(x.qd_radps, y.qd_radps) && SameBits(x.tau_Nm, y.tau_Nm)) << i;
    EXPECT_EQ(x.freshness.valid, y.freshness.valid);
    EXPECT_EQ(x.freshness.stale, y.freshness.stale);
    EXPECT_EQ(x.freshness.missed_cycles, y.freshness.missed_cycles);
  }
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(SameBits(a.sensors.imu.quat_wxyz[k], b.sensors.imu.quat_wxyz[k]));
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(SameBits(a.sensors.imu.gyro_radps[k], b.sensors.imu.gyro_radps[k]));
    EXPECT_TRUE(SameBits(a.sensors.imu.accel_mps2[k], b.sensors.imu.accel_mps2[k]));
  }
  EXPECT_EQ(a.sensors.imu.freshness.missed_cycles, b.sensors.imu.freshness.missed_cycles);
  for (std::size_t f = 0; f < fw::hal::kNumFeet; ++f) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(SameBits(a.sensors.foot_wrench[f].force_N[k], b.sensors.foot_wrench[f].force_N[k]));
      EXPECT_TRUE(SameBits(a.sensors.foot_wrench[f].torque_Nm[k], b.sensors.foot_wrench[f].torque_Nm[k]));
    }
    EXPECT_EQ(a.sensors.foot_wrench[f].freshness.valid, b.sensors.foot_wrench[f].freshness.valid);
  }
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.commands.motors_enabled, b.commands.motors_enabled);
  ASSERT_EQ(a.commands.num_joints, b.commands.num_joints);
  for (std::size_t i = 0; i < a.commands.num_joints; ++i) {
    const auto &x = a.commands.joints[i], &y = b.commands.joints[i];
    EXPECT_TRUE(SameBits(x.q_rad, y.q_rad) && SameBits(x.qd_radps, y.qd_radps) &&
                SameBits(x.kp_Nm_per_rad, y.kp_Nm_per_rad) && SameBits(x.kd_Nms_per_rad, y.kd_Nms_per_rad) &&
                SameBits(x.tau_ff_Nm, y.tau_ff_Nm))
        << i;
  }
}

std::vector<unsigned char> ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<unsigned char>((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

TEST(TickRecord, RoundTripIsBitExactForEveryField) {
  std::mt19937_64 rng(42);
  TickFileHeader h;
  h.contents = fw::app::kTickHasSensors | fw::app::kTickHasCommands;
  h.num_joints = 30;
  h.period_ns = 1000000;
  std::snprintf(h.source.data(), h.source.size(), "unit test");
  std::snprintf(h.controller.data(), h.controller.size(), "task=squat balance=on");
  const std::string path = TempPath("roundtrip");
  std::vector<std::unique_ptr<TickRecord>> written;
  TickWriter w;
  ASSERT_EQ(w.Open(path.c_str(), h), Status::kOk);
  for (int i = 0; i < 50; ++i) {
    written.push_back(std::make_unique<TickRecord>());
    Fill(rng, static_cast<std::uint16_t>(i % 31), written.back().get());
    ASSERT_EQ(w.Write(*written.back()), Status::kOk);
  }
  ASSERT_EQ(w.Close(), Status::kOk);
  EXPECT_EQ(ReadAll(path).size(), fw::app::kTickHeaderBytes + 50 * fw::app::TickRecordBytes(h));

  TickReader r;
  ASSERT_EQ(r.Open(path.c_str()), Status::kOk);
  EXPECT_EQ(r.header().num_joints, 30u);
  EXPECT_EQ(r.header().period_ns, 1000000);
  EXPECT_STREQ(r.header().source.data(), "unit test");
  EXPECT_STREQ(r.header().controller.data(), "task=squat balance=on");
  auto back = std::make_unique<TickRecord>();
  for (int i = 0; i < 50; ++i) {
    ASSERT_EQ(r.Next(back.get()), Status::kOk) << i;
    ExpectSame(*written[i], *back);
    for (std::size_t j = 30; j < fw::hal::kMaxJoints; ++j) {  // beyond the header's joints: zero
      EXPECT_EQ(Bits(back->sensors.joints[j].q_rad), 0u);
      EXPECT_EQ(Bits(back->commands.joints[j].tau_ff_Nm), 0u);
    }
  }
  EXPECT_EQ(r.Next(back.get()), Status::kNotFound);
}

TEST(TickRecord, ByteLayoutIsLittleEndianAsDocumented) {
  TickFileHeader h;
  h.contents = fw::app::kTickHasSensors;
  h.num_joints = 1;
  h.period_ns = 0x01020304;  // 16.9 ms
  const std::string path = TempPath("layout");
  auto rec = std::make_unique<TickRecord>();
  rec->tick = 0x1122334455667788ull;
  rec->t_ns = 5;
  rec->sensors.num_joints = 1;
  rec->sensors.joints[0].q_rad = 1.5;
  rec->sensors.joints[0].freshness = {true, false, 0x0304};
  TickWriter w;
  ASSERT_EQ(w.Open(path.c_str(), h), Status::kOk);
  ASSERT_EQ(w.Write(*rec), Status::kOk);
  ASSERT_EQ(w.Close(), Status::kOk);
  const std::vector<unsigned char> b = ReadAll(path);
  ASSERT_EQ(b.size(), 128 + fw::app::TickRecordBytes(h));
  EXPECT_EQ(std::string(b.begin(), b.begin() + 6), "FWTICK");
  EXPECT_EQ(b[8], 3);   // version, u32 LE
  EXPECT_EQ(b[12], 1);  // contents: sensors
  EXPECT_EQ(b[16], 1);  // num_joints
  EXPECT_EQ(b[24], 0x04);  // period_ns LE
  EXPECT_EQ(b[27], 0x01);
  EXPECT_EQ(b[31], 0x00);
  // header_crc (offset 20): CRC-32 of the header with the field taken as zero.
  std::vector<unsigned char> header(b.begin(), b.begin() + 128);
  const std::uint32_t stored = header[20] | header[21] << 8 | header[22] << 16 | static_cast<std::uint32_t>(header[23]) << 24;
  std::fill(header.begin() + 20, header.begin() + 24, 0);
  EXPECT_EQ(stored, fw::app::TickCrc32(header.data(), header.size()));
  // The record ends with the CRC-32 of its other bytes.
  const std::size_t n = fw::app::TickRecordBytes(h);
  const unsigned char* end = b.data() + 128 + n - 4;
  EXPECT_EQ(end[0] | end[1] << 8 | end[2] << 16 | static_cast<std::uint32_t>(end[3]) << 24,
            fw::app::TickCrc32(b.data() + 128, n - 4));
  const unsigned char* rec0 = b.data() + 128;
  EXPECT_EQ(rec0[0], 0x88);  // tick LE
  EXPECT_EQ(rec0[7], 0x11);
  EXPECT_EQ(rec0[8], 5);     // t_ns
  // sensors: t_ns (8), num_joints (2), then q of joint 0 as IEEE bits LE.
  EXPECT_EQ(rec0[24], 1);
  std::uint64_t q = 0;
  for (int i = 0; i < 8; ++i) q |= static_cast<std::uint64_t>(rec0[26 + i]) << (8 * i);
  EXPECT_EQ(q, Bits(1.5));
  const unsigned char* fresh = rec0 + 26 + 24;
  EXPECT_EQ(fresh[0], 1);
  EXPECT_EQ(fresh[1], 0);
  EXPECT_EQ(fresh[2], 0x04);
  EXPECT_EQ(fresh[3], 0x03);
}

TEST(TickRecord, RejectsBadHeadersFramesAndFiles) {
  TickWriter w;
  TickFileHeader h;
  h.contents = 0;
  EXPECT_EQ(w.Open(TempPath("bad").c_str(), h), Status::kInvalidInput);
  h.contents = fw::app::kTickHasSensors;
  h.num_joints = fw::hal::kMaxJoints + 1;
  EXPECT_EQ(w.Open(TempPath("bad").c_str(), h), Status::kInvalidInput);
  h.num_joints = 2;
  EXPECT_EQ(w.Open("/nonexistent-dir/x.tick", h), Status::kUnavailable);
  auto rec = std::make_unique<TickRecord>();
  EXPECT_EQ(w.Write(*rec), Status::kNotReady);
  const std::string path = TempPath("frames");
  ASSERT_EQ(w.Open(path.c_str(), h), Status::kOk);
  rec->sensors.num_joints = 3;  // more than the header's 2
  EXPECT_EQ(w.Write(*rec), Status::kInvalidInput);
  rec->sensors.num_joints = 2;
  ASSERT_EQ(w.Write(*rec), Status::kOk);
  ASSERT_EQ(w.Write(*rec), Status::kOk);
  ASSERT_EQ(w.Close(), Status::kOk);

  // Truncated: the second record loses its last byte.
  std::vector<unsigned char> bytes = ReadAll(path);
  bytes.pop_back();
  const std::string cut = TempPath("cut");
  std::ofstream(cut, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<long>(bytes.size()));
  TickReader r;
  ASSERT_EQ(r.Open(cut.c_str()), Status::kOk);
  EXPECT_EQ(r.Next(rec.get()), Status::kOk);
  EXPECT_EQ(r.Next(rec.get()), Status::kParseError);

  // Wrong magic, wrong version, a freshness flag out of range.
  std::vector<unsigned char> magic = ReadAll(path);
  magic[0] = 'X';
  const std::string m = TempPath("magic");
  std::ofstream(m, std::ios::binary).write(reinterpret_cast<const char*>(magic.data()), static_cast<long>(magic.size()));
  EXPECT_EQ(r.Open(m.c_str()), Status::kParseError);
  std::vector<unsigned char> ver = ReadAll(path);
  ver[8] = 1;  // the old 64-byte-header format
  const std::string v = TempPath("version");
  std::ofstream(v, std::ios::binary).write(reinterpret_cast<const char*>(ver.data()), static_cast<long>(ver.size()));
  EXPECT_EQ(r.Open(v.c_str()), Status::kParseError);
  std::vector<unsigned char> flag = ReadAll(path);
  flag[128 + 16 + 10 + 24] = 2;  // joint 0's valid byte
  const std::string f = TempPath("flag");
  std::ofstream(f, std::ios::binary).write(reinterpret_cast<const char*>(flag.data()), static_cast<long>(flag.size()));
  ASSERT_EQ(r.Open(f.c_str()), Status::kOk);
  EXPECT_EQ(r.Next(rec.get()), Status::kParseError);
  EXPECT_EQ(r.Open("/nonexistent-dir/x.tick"), Status::kUnavailable);
  EXPECT_EQ(r.Next(rec.get()), Status::kNotReady);
}

// The checksum is the standard CRC-32 (zlib's crc32): its check value.
TEST(TickRecord, Crc32IsTheIeeeCrc) {
  const char* text = "123456789";
  EXPECT_EQ(fw::app::TickCrc32(reinterpret_cast<const unsigned char*>(text), 9), 0xCBF43926u);
  EXPECT_EQ(fw::app::TickCrc32(reinterpret_cast<const unsigned char*>(text + 4), 5,
                               fw::app::TickCrc32(reinterpret_cast<const unsigned char*>(text), 4)),
            0xCBF43926u)
      << "continues across calls";
}

// A file of 20 records (sensors and commands, 2 joints) and helpers to damage it.
struct Damage {
  Damage() {
    TickFileHeader h;
    h.contents = fw::app::kTickHasSensors | fw::app::kTickHasCommands;
    h.num_joints = 2;
    path = TempPath("damage_ok");
    TickWriter w;
    EXPECT_EQ(w.Open(path.c_str(), h), Status::kOk);
    auto rec = std::make_unique<TickRecord>();
    rec->sensors.num_joints = 2;
    rec->commands.num_joints = 2;
    for (int k = 0; k < 20; ++k) {
      rec->tick = static_cast<std::uint64_t>(k);
      rec->sensors.joints[0].tau_Nm = 0.5 * k;
      EXPECT_EQ(w.Write(*rec), Status::kOk);
    }
    EXPECT_EQ(w.Close(), Status::kOk);
    bytes = ReadAll(path);
    record_bytes = fw::app::TickRecordBytes(h);
  }
  static void PutU32(unsigned char* p, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
  }
  // Rewrites the checksums so that a deliberate edit reaches the field checks.
  void FixHeaderCrc(std::vector<unsigned char>* b) const {
    PutU32(b->data() + 20, 0);
    PutU32(b->data() + 20, fw::app::TickCrc32(b->data(), 128));
  }
  void FixRecordCrc(std::vector<unsigned char>* b, std::size_t k) const {
    unsigned char* r = b->data() + 128 + k * record_bytes;
    PutU32(r + record_bytes - 4, fw::app::TickCrc32(r, record_bytes - 4));
  }
  std::string Write(const std::vector<unsigned char>& b, const std::string& name) const {
    const std::string p = TempPath(name);
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<long>(b.size()));
    return p;
  }
  std::string path;
  std::vector<unsigned char> bytes;
  std::size_t record_bytes = 0;
};

// Issue 17 item 13: every header problem gave the same parse_error; now each says which check.
TEST(TickRecord, EachHeaderProblemIsNamed) {
  const Damage d;
  struct Case {
    const char* name;
    std::vector<unsigned char> bytes;
    const char* reason;
  };
  std::vector<Case> cases;
  cases.push_back({"empty", {}, "0 bytes, shorter than the 128-byte header"});
  cases.push_back({"short", std::vector<unsigned char>(d.bytes.begin(), d.bytes.begin() + 100), "100 bytes, shorter"});
  auto edit = [&](const char* name, std::size_t offset, unsigned char value, bool fix, const char* reason) {
    std::vector<unsigned char> b = d.bytes;
    b[offset] = value;
    if (fix) d.FixHeaderCrc(&b);
    cases.push_back({name, b, reason});
  };
  edit("magic", 0, 'X', true, "not a tick recording (it does not start with the FWTICK magic)");
  edit("lower", 0, 'f', true, "not a tick recording");
  edit("v1", 8, 1, true, "version 1; this build reads version 3 (record it again)");
  edit("v2", 8, 2, true, "version 2; this build reads version 3");
  edit("source", 40, 'Z', false, "header checksum mismatch");
  edit("controller", 100, 1, false, "header checksum mismatch");
  edit("contents0", 12, 0, true, "contents 0x0: must be sensors (0x1), commands (0x2) or both");
  edit("contents83", 12, 0x83, true, "contents 0x83");
  edit("joints41", 16, 41, true, "41 joints; the firmware holds at most 40");
  {
    std::vector<unsigned char> b = d.bytes;
    for (int i = 0; i < 8; ++i) b[24 + i] = 0;  // period 0
    d.FixHeaderCrc(&b);
    cases.push_back({"period0", b, "period_ns 0 outside [1000, 1000000000]"});
    for (int i = 0; i < 8; ++i) b[24 + i] = 0xFF;  // -1
    d.FixHeaderCrc(&b);
    cases.push_back({"period-1", b, "period_ns -1 outside"});
    for (int i = 0; i < 8; ++i) b[24 + i] = 0;
    b[31] = 0x40;  // 2^62
    d.FixHeaderCrc(&b);
    cases.push_back({"period2^62", b, "period_ns 4611686018427387904 outside"});
  }
  for (const Case& c : cases) {
    TickReader r;
    EXPECT_EQ(r.Open(d.Write(c.bytes, c.name).c_str()), Status::kParseError) << c.name;
    EXPECT_NE(std::string(r.error()).find(c.reason), std::string::npos) << c.name << ": " << r.error();
  }
  TickReader r;
  EXPECT_EQ(r.Open(::testing::TempDir().c_str()), Status::kUnavailable);
  EXPECT_STREQ(r.error(), "is a directory, not a tick recording");
  ASSERT_EQ(r.Open(d.path.c_str()), Status::kOk);
  EXPECT_STREQ(r.error(), "");
}

// Before the checksum, one flipped bit in a torque during start-up, or in the tick counter,
// replayed with the same digest (the probe's section 5).
TEST(TickRecord, AFlippedBitAnywhereInARecordIsDetected) {
  const Damage d;
  auto rec = std::make_unique<TickRecord>();
  for (std::size_t offset : {std::size_t{0}, std::size_t{9}, std::size_t{42}, d.record_bytes - 5, d.record_bytes - 1}) {
    for (int bit = 0; bit < 8; bit += 7) {
      std::vector<unsigned char> b = d.bytes;
      b[128 + 10 * d.record_bytes + offset] ^= static_cast<unsigned char>(1u << bit);
      TickReader r;
      ASSERT_EQ(r.Open(d.Write(b, "flip").c_str()), Status::kOk);
      Status s = Status::kOk;
      int k = 0;
      for (; k < 20 && s == Status::kOk; ++k) s = r.Next(rec.get());
      EXPECT_EQ(s, Status::kParseError) << "offset " << offset << " bit " << bit;
      EXPECT_EQ(k, 11) << "fails at record 10";
      EXPECT_STREQ(r.error(), "record 10: checksum mismatch (the record is damaged)");
    }
  }
}

TEST(TickRecord, FieldChecksAreNamed) {
  const Damage d;
  // Sensors: tick 8 | t_ns 8 | t_ns 8 | num_joints 2 | 2 joints x 28 | imu 84 | 2 feet x 52;
  // commands: status 4 | enabled 1 | num_joints 2 | ...
  const std::size_t sensors = 16, commands = 16 + 8 + 2 + 2 * 28 + 84 + 2 * 52;
  const struct {
    std::size_t offset;
    unsigned char value;
    const char* reason;
  } cases[] = {
      {commands, 200, "record 3: status 200 is not a fw::Status"},
      {commands + 4, 2, "record 3: motors_enabled byte 2 is not 0 or 1"},
      {commands + 5, 3, "record 3: the command frame has 3 joints, the header 2"},
      {sensors + 8, 3, "record 3: the sensor frame has 3 joints, the header 2"},
      {sensors + 10 + 24, 2, "record 3: a freshness flag byte is not 0 or 1"},
  };
  auto rec = std::make_unique<TickRecord>();
  for (const auto& c : cases) {
    std::vector<unsigned char> b = d.bytes;
    b[128 + 3 * d.record_bytes + c.offset] = c.value;
    d.FixRecordCrc(&b, 3);
    TickReader r;
    ASSERT_EQ(r.Open(d.Write(b, "field").c_str()), Status::kOk);
    for (int k = 0; k < 3; ++k) ASSERT_EQ(r.Next(rec.get()), Status::kOk);
    EXPECT_EQ(r.Next(rec.get()), Status::kParseError) << c.reason;
    EXPECT_STREQ(r.error(), c.reason);
  }
  std::vector<unsigned char> b = d.bytes;
  b.resize(128 + 5 * d.record_bytes + 7);
  TickReader r;
  ASSERT_EQ(r.Open(d.Write(b, "cut").c_str()), Status::kOk);
  for (int k = 0; k < 5; ++k) ASSERT_EQ(r.Next(rec.get()), Status::kOk);
  EXPECT_EQ(r.Next(rec.get()), Status::kParseError);
  EXPECT_NE(std::string(r.error()).find("record 5: truncated (7 of"), std::string::npos) << r.error();
}

}  // namespace
