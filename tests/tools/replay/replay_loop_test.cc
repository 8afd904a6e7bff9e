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

#include "firmware/app/replay_loop.h"
#include "firmware/app/tick_record.h"
#include "firmware/controller/controller.h"
#include "firmware/controller/controller_variant.h"
#include "gen/robot_model.h"
#include "gtest/gtest.h"
#include "tools/replay/pacing_hooks.h"
#include "tools/replay/stream_compare.h"

namespace {

using fw::Status;

constexpr int kTicks = 1500;  // waiting, 1 s ramp, holding

using fw::controller::Controller;

// The robot's default controller (the hold posture), as fw-robot configures it.
Status ConfigureDefault(Controller* c) {
  fw::controller::ControllerConfig config;
  const Status s = fw::controller::MakeControllerConfig(fw::controller::ControllerVariant{}, &config);
  return s == Status::kOk ? c->Configure(config) : s;
}

fw::app::ReplayLoop g_loop;

// Replays `rec` through `c` into `out` ("": no output); the loop's status.
Status Replay(Controller* c, const std::string& rec, const std::string& out, const fw::app::ReplayOptions& o,
              fw::app::ReplayHooks* hooks = nullptr) {
  return g_loop.Run(rec.c_str(), out.empty() ? nullptr : out.c_str(), c, o, hooks);
}

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "replay_" + name; }

std::vector<unsigned char> ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<unsigned char>((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// Writes a recording: joints report from tick 3 on (q drifting sinusoidally, 1 ms ticks), the
// commands are those of a controller stepped directly on the same frames.
void MakeRecording(const std::string& path, int tamper_tick = -1) {
  static Controller direct;
  ASSERT_EQ(ConfigureDefault(&direct), Status::kOk);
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
    r->status = direct.Step(r->sensors, r->t_ns, &r->commands);
    if (k == tamper_tick) r->commands.joints[4].q_rad = std::nextafter(r->commands.joints[4].q_rad, 10.0);
    ASSERT_EQ(w.Write(*r), Status::kOk);
  }
  ASSERT_EQ(w.Close(), Status::kOk);
}

TEST(Replay, ReproducesTheRecordedCommandsAndRepeatsByteForByte) {
  const std::string rec = TempPath("rec"), a = TempPath("a"), b = TempPath("b");
  MakeRecording(rec);
  static Controller controller;
  ASSERT_EQ(ConfigureDefault(&controller), Status::kOk);
  std::string error;
  ASSERT_EQ(Replay(&controller, rec, a, {}), Status::kOk);
  const fw::app::ReplayStats s1 = g_loop.stats();
  EXPECT_EQ(s1.ticks, static_cast<std::uint64_t>(kTicks));
  EXPECT_EQ(s1.recorded_compared, static_cast<std::uint64_t>(kTicks));
  EXPECT_EQ(s1.recorded_mismatches, 0u);
  // The same controller object again (Replay resets it): the same bytes.
  ASSERT_EQ(Replay(&controller, rec, b, {}), Status::kOk);
  const fw::app::ReplayStats s2 = g_loop.stats();
  EXPECT_EQ(s1.digest, s2.digest);
  const std::vector<unsigned char> ba = ReadAll(a), bb = ReadAll(b);
  EXPECT_EQ(ba.size(), fw::app::kTickHeaderBytes + kTicks * (16 + 4 + 1 + 2 + fw::RobotModel::kNumJoints * 40u));
  EXPECT_TRUE(ba == bb);
  fw::replay::StreamDiff d;
  ASSERT_TRUE(fw::replay::CompareStreams(a, b, &d, &error)) << error;
  EXPECT_TRUE(d.identical());
  EXPECT_EQ(d.ticks, static_cast<std::uint64_t>(kTicks));
}

TEST(Replay, OutputDoesNotDependOnPacing) {
  const std::string rec = TempPath("rec_pace"), fast = TempPath("fast"), slow = TempPath("slow");
  MakeRecording(rec);
  static Controller controller;
  ASSERT_EQ(ConfigureDefault(&controller), Status::kOk);
  fw::app::ReplayOptions o;
  o.max_ticks = 400;
  ASSERT_EQ(Replay(&controller, rec, fast, o), Status::kOk);
  fw::replay::PacingHooks pacing(100, 500, 7);  // 0.1 .. 0.6 ms between ticks, pseudo-random
  ASSERT_EQ(Replay(&controller, rec, slow, o, &pacing), Status::kOk);
  EXPECT_EQ(g_loop.stats().ticks, 400u);
  EXPECT_TRUE(ReadAll(fast) == ReadAll(slow));
}

TEST(Replay, CatchesATamperedRecordedCommandAtItsTick) {
  const std::string rec = TempPath("rec_tamper");
  MakeRecording(rec, 1234);
  static Controller controller;
  ASSERT_EQ(ConfigureDefault(&controller), Status::kOk);
  ASSERT_EQ(Replay(&controller, rec, "", {}), Status::kOk);
  EXPECT_EQ(g_loop.stats().recorded_mismatches, 1u);
  EXPECT_EQ(g_loop.stats().first_mismatch_tick, 1234u);
}

TEST(Replay, RefusesFilesWithoutSensorFrames) {
  const std::string rec = TempPath("rec_src"), cmds = TempPath("cmds_only");
  MakeRecording(rec);
  static Controller controller;
  ASSERT_EQ(ConfigureDefault(&controller), Status::kOk);
  ASSERT_EQ(Replay(&controller, rec, cmds, {}), Status::kOk);
  EXPECT_EQ(Replay(&controller, cmds, "", {}), Status::kInvalidInput);
  EXPECT_EQ(g_loop.failure(), fw::app::ReplayFailure::kNoSensors);
  EXPECT_NE(Replay(&controller, TempPath("missing"), "", {}), Status::kOk);
  EXPECT_EQ(g_loop.failure(), fw::app::ReplayFailure::kOpenInput);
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
  static Controller controller;
  ASSERT_EQ(ConfigureDefault(&controller), Status::kOk);
  std::string error;
  ASSERT_EQ(Replay(&controller, rec, a, {}), Status::kOk);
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
