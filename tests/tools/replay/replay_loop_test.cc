// replay_loop_test.cc: the replay runner over a synthetic recording whose commands came from
// stepping the robot's controller directly: the replay reproduces them bit for bit, twice the
// same bytes, the same bytes whatever the pacing, a tampered command is caught at its tick; and
// the stream comparison (bit identity, ULP distance, the differing field).
#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "firmware/app/robot_controller.h"
#include "firmware/app/tick_record.h"
#include "gen/robot_model.h"
#include "gtest/gtest.h"
#include "tools/replay/replay_loop.h"
#include "tools/replay/stream_compare.h"

namespace {

using fw::Status;

constexpr int kTicks = 1500;  // waiting, 1 s ramp, holding

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "replay_" + name; }

std::vector<unsigned char> ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<unsigned char>((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// Writes a recording: joints report from tick 3 on (q drifting sinusoidally, 1 ms ticks), the
// commands are those of a controller stepped directly on the same frames.
void MakeRecording(const std::string& path, int tamper_tick = -1) {
  static fw::app::RobotController direct;
  ASSERT_EQ(direct.Configure(), Status::kOk);
  fw::app::TickFileHeader h;
  h.contents = fw::app::kTickHasSensors | fw::app::kTickHasCommands;
  h.num_joints = fw::RobotModel::kNumJoints;
  h.period_ns = 1000000;
  fw::app::TickWriter w;
  ASSERT_EQ(w.Open(path.c_str(), h), Status::kOk);
  auto r = std::make_unique<fw::app::TickRecord>();
  for (int k = 0; k < kTicks; ++k) {
    r->tick = static_cast<std::uint64_t>(k);
    r->t_ns = static_cast<std::int64_t>(k) * 1000000;
    r->sensors.t_ns = r->t_ns;
    r->sensors.num_joints = fw::RobotModel::kNumJoints;
    for (int i = 0; i < fw::RobotModel::kNumJoints; ++i) {
      auto& j = r->sensors.joints[static_cast<std::size_t>(i)];
      j.q_rad = 0.1 * std::sin(0.001 * k + i);
      j.qd_radps = 0.1 * std::cos(0.001 * k + i);
      j.freshness = {k >= 3, k < 3, static_cast<std::uint16_t>(k < 3 ? k : 0)};
    }
    r->commands = fw::hal::CommandFrame{};
    r->status = direct.Step(r->sensors, static_cast<double>(r->t_ns) * 1e-9, &r->commands);
    if (k == tamper_tick) r->commands.joints[4].q_rad = std::nextafter(r->commands.joints[4].q_rad, 10.0);
    ASSERT_EQ(w.Write(*r), Status::kOk);
  }
  ASSERT_EQ(w.Close(), Status::kOk);
}

TEST(Replay, ReproducesTheRecordedCommandsAndRepeatsByteForByte) {
  const std::string rec = TempPath("rec"), a = TempPath("a"), b = TempPath("b");
  MakeRecording(rec);
  static fw::app::RobotController controller;
  ASSERT_EQ(controller.Configure(), Status::kOk);
  fw::replay::ReplayStats s1, s2;
  std::string error;
  ASSERT_TRUE(fw::replay::Replay(&controller, rec, a, {}, nullptr, &s1, &error)) << error;
  EXPECT_EQ(s1.ticks, static_cast<std::uint64_t>(kTicks));
  EXPECT_EQ(s1.recorded_compared, static_cast<std::uint64_t>(kTicks));
  EXPECT_EQ(s1.recorded_mismatches, 0u);
  // The same controller object again (Replay resets it): the same bytes.
  ASSERT_TRUE(fw::replay::Replay(&controller, rec, b, {}, nullptr, &s2, &error)) << error;
  EXPECT_EQ(s1.digest, s2.digest);
  const std::vector<unsigned char> ba = ReadAll(a), bb = ReadAll(b);
  EXPECT_EQ(ba.size(), fw::app::kTickHeaderBytes + kTicks * (16 + 4 + 1 + 2 + fw::RobotModel::kNumJoints * 40u + 4));  // + CRC
  EXPECT_TRUE(ba == bb);
  fw::replay::StreamDiff d;
  ASSERT_TRUE(fw::replay::CompareStreams(a, b, &d, &error)) << error;
  EXPECT_TRUE(d.identical());
  EXPECT_EQ(d.ticks, static_cast<std::uint64_t>(kTicks));
}

TEST(Replay, OutputDoesNotDependOnPacing) {
  const std::string rec = TempPath("rec_pace"), fast = TempPath("fast"), slow = TempPath("slow");
  MakeRecording(rec);
  static fw::app::RobotController controller;
  ASSERT_EQ(controller.Configure(), Status::kOk);
  fw::replay::ReplayOptions o;
  o.max_ticks = 400;
  fw::replay::ReplayStats s;
  std::string error;
  ASSERT_TRUE(fw::replay::Replay(&controller, rec, fast, o, nullptr, &s, &error)) << error;
  o.pace_us = 100;   // 0.1 .. 0.6 ms between ticks, pseudo-random
  o.jitter_us = 500;
  o.jitter_seed = 7;
  ASSERT_TRUE(fw::replay::Replay(&controller, rec, slow, o, nullptr, &s, &error)) << error;
  EXPECT_EQ(s.ticks, 400u);
  EXPECT_TRUE(ReadAll(fast) == ReadAll(slow));
}

TEST(Replay, CatchesATamperedRecordedCommandAtItsTick) {
  const std::string rec = TempPath("rec_tamper");
  MakeRecording(rec, 1234);
  static fw::app::RobotController controller;
  ASSERT_EQ(controller.Configure(), Status::kOk);
  fw::replay::ReplayStats s;
  std::string error;
  ASSERT_TRUE(fw::replay::Replay(&controller, rec, "", {}, nullptr, &s, &error)) << error;
  EXPECT_EQ(s.recorded_mismatches, 1u);
  EXPECT_EQ(s.first_mismatch_tick, 1234u);
}

TEST(Replay, RefusesFilesWithoutSensorFrames) {
  const std::string rec = TempPath("rec_src"), cmds = TempPath("cmds_only");
  MakeRecording(rec);
  static fw::app::RobotController controller;
  ASSERT_EQ(controller.Configure(), Status::kOk);
  fw::replay::ReplayStats s;
  std::string error;
  ASSERT_TRUE(fw::replay::Replay(&controller, rec, cmds, {}, nullptr, &s, &error)) << error;
  EXPECT_FALSE(fw::replay::Replay(&controller, cmds, "", {}, nullptr, &s, &error));
  EXPECT_NE(error.find("no sensor frames"), std::string::npos) << error;
  EXPECT_FALSE(fw::replay::Replay(&controller, TempPath("missing"), "", {}, nullptr, &s, &error));
}

TEST(StreamCompare, UlpDistance) {
  EXPECT_EQ(fw::replay::UlpDistance(1.0, 1.0), 0u);
  EXPECT_EQ(fw::replay::UlpDistance(1.0, std::nextafter(1.0, 2.0)), 1u);
  EXPECT_EQ(fw::replay::UlpDistance(std::nextafter(1.0, 2.0), 1.0), 1u);
  EXPECT_EQ(fw::replay::UlpDistance(-0.0, 0.0), 1u);
  EXPECT_EQ(fw::replay::UlpDistance(-std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::denorm_min()), 3u);
  double x = 3.0;
  for (int i = 0; i < 5; ++i) x = std::nextafter(x, -10.0);
  EXPECT_EQ(fw::replay::UlpDistance(3.0, x), 5u);
}

TEST(StreamCompare, FindsTheDifferingFieldAndTick) {
  const std::string rec = TempPath("rec_cmp"), a = TempPath("cmp_a"), b = TempPath("cmp_b");
  MakeRecording(rec);
  static fw::app::RobotController controller;
  ASSERT_EQ(controller.Configure(), Status::kOk);
  fw::replay::ReplayStats s;
  std::string error;
  ASSERT_TRUE(fw::replay::Replay(&controller, rec, a, {}, nullptr, &s, &error)) << error;
  // b: a copy of a with joint 3's q at tick 1400 moved by 2 ULP.
  fw::app::TickReader in;
  ASSERT_EQ(in.Open(a.c_str()), Status::kOk);
  fw::app::TickWriter out;
  ASSERT_EQ(out.Open(b.c_str(), in.header()), Status::kOk);
  auto r = std::make_unique<fw::app::TickRecord>();
  while (in.Next(r.get()) == Status::kOk) {
    if (r->tick == 1400) {
      double& q = r->commands.joints[3].q_rad;
      q = std::nextafter(std::nextafter(q, 10.0), 10.0);
    }
    ASSERT_EQ(out.Write(*r), Status::kOk);
  }
  ASSERT_EQ(out.Close(), Status::kOk);
  fw::replay::StreamDiff d;
  ASSERT_TRUE(fw::replay::CompareStreams(a, b, &d, &error)) << error;
  EXPECT_FALSE(d.identical());
  EXPECT_EQ(d.differing_ticks, 1u);
  EXPECT_EQ(d.first_differing_tick, 1400u);
  EXPECT_EQ(d.differing_values, 1u);
  EXPECT_EQ(d.max_ulp_diff, 2u);
  EXPECT_EQ(d.max_field, "j3.q");
  EXPECT_GT(d.max_abs_diff, 0.0);
}

}  // namespace
