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
  h.period_ns = 0x0102030405060708;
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
  EXPECT_EQ(b[8], 2);   // version, u32 LE
  EXPECT_EQ(b[12], 1);  // contents: sensors
  EXPECT_EQ(b[16], 1);  // num_joints
  EXPECT_EQ(b[24], 0x08);  // period_ns LE
  EXPECT_EQ(b[31], 0x01);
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

}  // namespace
