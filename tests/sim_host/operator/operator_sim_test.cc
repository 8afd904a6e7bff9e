// operator_sim_test.cc: the operator channel over real UDP loopback against the simulated robot
// (the robot's own runtime, controller and plant): a reach driven by the operator, and heartbeat
// loss holding the hand where it is; heartbeat loss while walking -> the robot
// finishes its step and stands (the stop in the cycle the timeout passes, standing within the
// stated bound), motion refused until a reset; e-stop -> every actuator damped in the cycle the
// message is polled in, latched; a flood of malformed, wrong-key and misdirected datagrams far
// above the control rate leaves every command the controller sends bit-identical to a quiet run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "firmware/app/operator_setup.h"
#include "firmware/operator/operator_message.h"
#include "hal/udp/udp_operator_link.h"
#include "sim_host/lockstep_runner.h"
#include "sim_host/sim_options.h"

namespace fw::sim {
namespace {

constexpr std::uint32_t kLoopback = 0x7f000001u;
constexpr int kHeartbeatMs = 200;  // = 200 cycles at 1 kHz

std::uint16_t FreePort() {
  hal::udp::UdpOperatorLink probe;
  int err = 0;
  EXPECT_EQ(probe.Open({kLoopback, 0}, {kLoopback, 1}, &err), Status::kOk);
  return probe.local_port();
}

std::string KeyFile() {
  const std::string path = ::testing::TempDir() + "operator_sim_test_" + std::to_string(::getpid()) + ".key";
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fputs("00112233445566778899aabbccddeeff00112233445566778899aabbccddeeff\n", f);
  std::fclose(f);
  ::chmod(path.c_str(), 0600);
  return path;
}

op::HmacKey Key() {
  std::uint8_t k[32];
  for (int i = 0; i < 32; ++i) k[i] = static_cast<std::uint8_t>((i % 16) * 0x11);  // the file's bytes
  op::HmacKey key;
  IgnoreStatus(key.Set(k, 32), "32 bytes");
  return key;
}

bool AllDamping(const hal::CommandFrame& c) {
  for (std::size_t i = 0; i < c.num_joints; ++i) {
    const hal::JointCommand& j = c.joints[i];
    if (j.kp_Nm_per_rad != 0.0 || !(j.kd_Nms_per_rad > 0.0) || j.tau_ff_Nm != 0.0) return false;
  }
  return c.num_joints > 0 && c.motors_enabled;
}

// A simulated robot with its operator channel and the operator's end of the link.
struct Rig {
  Rig(const char* scenario, double duration_s, std::vector<const char*> extra = {}) : key_file(KeyFile()) {
    const std::uint16_t robot_port = FreePort();
    int err = 0;
    EXPECT_EQ(op_link.Open({kLoopback, 0}, {kLoopback, robot_port}, &err), Status::kOk);
    const std::string port = std::to_string(robot_port), peer = std::to_string(op_link.local_port()),
                      dur = std::to_string(duration_s), hb = std::to_string(kHeartbeatMs);
    std::vector<const char*> args = {"sim", "--scenario", scenario, "--duration", dur.c_str(), "--quiet",
                                     "--operator-port", port.c_str(), "--operator-peer-port", peer.c_str(),
                                     "--operator-key", key_file.c_str(), "--operator-heartbeat-ms", hb.c_str()};
    args.insert(args.end(), extra.begin(), extra.end());
    std::string error, help;
    EXPECT_EQ(ParseSimArgs(static_cast<int>(args.size()), args.data(), &options, &error, &help), 0) << error;
    EXPECT_TRUE(runner.Init(options, &error)) << error;
  }
  ~Rig() { std::remove(key_file.c_str()); }
  const op::OperatorChannel& channel() const { return runner.operator_stack()->channel; }
  void Send(op::MessageType type, double vx = 0.0) {
    op::Command c;
    c.type = type;
    c.vx_mps = vx;
    Send(c);
  }
  void Send(op::Command c) {
    c.seq = ++seq;
    std::uint8_t b[op::kMaxMessageBytes];
    std::size_t n = 0;
    ASSERT_EQ(op::EncodeCommand(c, key, b, sizeof b, &n), Status::kOk);
    ASSERT_EQ(op_link.Send(b, n), Status::kOk);
  }
  // Sends and ticks until the channel has authenticated it (loopback delivery is immediate in
  // practice; the bound only keeps a broken link from hanging the test). Returns the cycle it was
  // polled in.
  std::uint64_t SendAndTick(op::MessageType type, double vx = 0.0) {
    op::Command c;
    c.type = type;
    c.vx_mps = vx;
    return SendAndTick(c);
  }
  std::uint64_t SendAndTick(const op::Command& c) {
    const std::uint64_t before = channel().stats().authenticated;
    Send(c);
    for (int k = 0; k < 100; ++k) {
      const std::uint64_t cycle = runner.runtime().cycle();
      runner.Tick();
      if (channel().stats().authenticated > before) return cycle;
    }
    ADD_FAILURE() << "the robot did not take the datagram";
    return 0;
  }
  void TickUntilWholeBody() {
    for (int k = 0; k < 5000 && runner.controller().mode() != controller::ControllerMode::kBalance; ++k) runner.Tick();
    ASSERT_EQ(runner.controller().mode(), controller::ControllerMode::kBalance);
  }
  double PelvisZ() const { return runner.world().LinkPose(runner.robot().root_link()).translation().z(); }

  std::string key_file;
  op::HmacKey key = Key();
  hal::udp::UdpOperatorLink op_link;
  SimOptions options;
  LockstepRunner runner;
  std::uint64_t seq = 0;
};

TEST(OperatorSim, HeartbeatLossWhileWalkingFinishesTheStepStandsAndRefusesMotionUntilReset) {
  Rig r("walk", 12.0);
  r.TickUntilWholeBody();
  EXPECT_EQ(r.channel().state(), op::ChannelState::kNoOperator);
  r.SendAndTick(op::MessageType::kWalkVelocity, 0.3);
  // Walk for 2 s with heartbeats every 50 cycles.
  std::uint64_t last_heard = 0;
  for (int k = 0; k < 40; ++k) {
    for (int i = 0; i < 49; ++i) r.runner.Tick();
    last_heard = r.SendAndTick(op::MessageType::kHeartbeat);
  }
  ASSERT_EQ(r.runner.controller().walking().mode(), walking::WalkMode::kWalking);
  // Silence: the stop comes in cycle last_heard + timeout + 1, in whole-body control.
  const std::uint64_t timeout = 200;
  while (r.channel().stats().heartbeat_stops == 0 && r.runner.runtime().cycle() < last_heard + 2 * timeout) r.runner.Tick();
  EXPECT_EQ(r.channel().stats().heartbeat_stop_cycle, last_heard + timeout + 1);
  EXPECT_EQ(r.channel().state(), op::ChannelState::kLocked);
  // The walking controller finishes the step in progress, closes the feet and stands: within
  // 2.5 s (the step in progress and one closing step at the 0.8 s default step time, plus the
  // double-support settle; measured: see firmware/operator/README.md).
  const std::uint64_t stop_cycle = r.channel().stats().heartbeat_stop_cycle;
  while (r.runner.controller().walking().mode() != walking::WalkMode::kStanding &&
         r.runner.runtime().cycle() < stop_cycle + 2500) {
    r.runner.Tick();
  }
  const std::uint64_t standing_after = r.runner.runtime().cycle() - stop_cycle;
  std::printf("heartbeat stop at cycle %llu (last heard %llu); standing %llu cycles later\n",
              static_cast<unsigned long long>(stop_cycle), static_cast<unsigned long long>(last_heard),
              static_cast<unsigned long long>(standing_after));
  EXPECT_EQ(r.runner.controller().walking().mode(), walking::WalkMode::kStanding);
  EXPECT_LE(standing_after, 2500u);
  // Motion is refused while locked; the robot stays standing (not damped, upright).
  r.SendAndTick(op::MessageType::kWalkVelocity, 0.3);
  EXPECT_EQ(r.channel().stats().results[static_cast<std::size_t>(op::CommandResult::kRefusedLocked)], 1u);
  for (int k = 0; k < 1000; ++k) r.runner.Tick();
  EXPECT_EQ(r.runner.controller().walking().mode(), walking::WalkMode::kStanding);
  EXPECT_FALSE(r.runner.runtime().safety().tripped());
  EXPECT_EQ(r.runner.runtime().stats().damping_cycles, 0u);
  EXPECT_GT(r.PelvisZ(), 0.75);
  // A reset unlocks: walking is accepted again.
  r.SendAndTick(op::MessageType::kReset);
  EXPECT_EQ(r.channel().state(), op::ChannelState::kActive);
  r.SendAndTick(op::MessageType::kWalkVelocity, 0.2);
  EXPECT_EQ(r.channel().stats().results[static_cast<std::size_t>(op::CommandResult::kAccepted)], 43u);
}

TEST(OperatorSim, EstopDampsEveryActuatorInTheCycleItIsPolledAndLatches) {
  Rig r("walk", 6.0);
  r.TickUntilWholeBody();
  r.SendAndTick(op::MessageType::kWalkVelocity, 0.3);
  for (int k = 0; k < 10; ++k) {
    for (int i = 0; i < 49; ++i) r.runner.Tick();
    r.SendAndTick(op::MessageType::kHeartbeat);
  }
  ASSERT_EQ(r.runner.runtime().stats().damping_cycles, 0u);
  const std::uint64_t polled = r.SendAndTick(op::MessageType::kEstop);
  // The very cycle that polled the e-stop sent the damping command (0 cycles of delay).
  EXPECT_EQ(r.channel().stats().estop_cycle, polled);
  EXPECT_EQ(r.runner.runtime().stats().first_damping_cycle, polled);
  EXPECT_TRUE(AllDamping(r.runner.last_commands()));
  // Latched: heartbeats and motion commands change nothing, every later cycle damps.
  for (int k = 0; k < 5; ++k) {
    r.SendAndTick(op::MessageType::kWalkVelocity, 0.3);
    for (int i = 0; i < 40; ++i) {
      r.runner.Tick();
      ASSERT_TRUE(AllDamping(r.runner.last_commands()));
    }
  }
  EXPECT_TRUE(r.channel().damping_requested());
  EXPECT_EQ(r.runner.runtime().stats().damping_cycles, r.runner.runtime().cycle() - polled);
  EXPECT_EQ(r.channel().stats().results[static_cast<std::size_t>(op::CommandResult::kRefusedLocked)], 5u);
}

TEST(OperatorSim, ReachDrivenByTheOperatorThenHeartbeatLossHoldsTheHand) {
  // The reach scenario's own command is put off (--start-after 1000 s): the operator drives.
  Rig r("reach", 7.0, {"--target", "0.45,-0.25,1.10", "--start-after", "1000"});
  r.TickUntilWholeBody();
  for (int k = 0; k < 100; ++k) r.runner.Tick();
  op::Command reach;
  reach.type = op::MessageType::kReach;
  reach.reach.hand = 1;
  reach.reach.pos_m = {0.45, -0.25, 1.10};
  reach.reach.duration_s = 1.5;
  r.SendAndTick(reach);
  ASSERT_EQ(r.channel().stats().results[static_cast<std::size_t>(op::CommandResult::kAccepted)], 1u);
  const manipulation::ManipulationBehaviour& m = r.runner.controller().manipulation();
  for (int k = 0; k < 50; ++k) {  // 2.5 s with heartbeats
    for (int i = 0; i < 49; ++i) r.runner.Tick();
    r.SendAndTick(op::MessageType::kHeartbeat);
  }
  const double err_m = (m.ik_output().hand_pos_m[1] - Vec3(0.45, -0.25, 1.10)).norm();
  std::printf("operator reach: IK palm %.1f mm from the goal after 2.5 s\n", 1e3 * err_m);
  EXPECT_LT(err_m, 0.02);
  // A second reach, then silence: the heartbeat stop holds the hand where it is.
  reach.reach.pos_m = {0.45, -0.40, 0.95};
  reach.reach.duration_s = 2.0;
  r.SendAndTick(reach);
  while (r.channel().stats().heartbeat_stops == 0) r.runner.Tick();
  EXPECT_EQ(m.mode(), manipulation::ManipulationMode::kHold);
  const Vec3 held = m.ik_output().hand_pos_m[1];
  for (int k = 0; k < 1000; ++k) r.runner.Tick();
  // It settles where it was (measured: within 1 cm) and does not go on to the goal 0.21 m away.
  const double moved_m = (m.ik_output().hand_pos_m[1] - held).norm();
  const double left_m = (m.ik_output().hand_pos_m[1] - Vec3(0.45, -0.40, 0.95)).norm();
  std::printf("operator reach: after the heartbeat stop the palm moved %.1f mm, %.0f mm short of the goal\n",
              1e3 * moved_m, 1e3 * left_m);
  EXPECT_LT(moved_m, 0.02);
  EXPECT_GT(left_m, 0.15);
  EXPECT_FALSE(r.runner.runtime().safety().tripped());
}

// The garbage a flood sends: random bytes, truncated and bit-flipped copies of a valid command,
// the same command under another key, and a correctly keyed status (the wrong direction).
std::vector<std::vector<std::uint8_t>> Garbage(const op::HmacKey& key) {
  std::vector<std::vector<std::uint8_t>> g;
  std::mt19937 rng(22);
  op::Command c;
  c.type = op::MessageType::kWalkVelocity;
  c.seq = 1ull << 40;
  c.vx_mps = 1.0;
  std::vector<std::uint8_t> valid(op::kMaxMessageBytes);
  std::size_t n = 0;
  IgnoreStatus(op::EncodeCommand(c, key, valid.data(), valid.size(), &n), "valid");
  valid.resize(n);
  op::HmacKey other;
  const std::uint8_t zeros[32] = {};
  IgnoreStatus(other.Set(zeros, 32), "valid");
  std::vector<std::uint8_t> wrong(op::kMaxMessageBytes);
  IgnoreStatus(op::EncodeCommand(c, other, wrong.data(), wrong.size(), &n), "valid");
  wrong.resize(n);
  std::vector<std::uint8_t> status(op::kMaxMessageBytes);
  IgnoreStatus(op::EncodeStatus(op::StatusReport{}, 1ull << 41, key, status.data(), status.size(), &n), "valid");
  status.resize(n);
  for (int k = 0; k < 64; ++k) {
    std::vector<std::uint8_t> d = valid;
    switch (k % 5) {
      case 0: d.resize(rng() % 900); for (auto& x : d) x = static_cast<std::uint8_t>(rng()); break;
      case 1: d.resize(rng() % valid.size()); break;
      case 2: d[rng() % d.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8)); break;
      case 3: d = wrong; break;
      case 4: d = status; break;
    }
    g.push_back(d);
  }
  return g;
}

TEST(OperatorSim, FloodOfBadDatagramsChangesNoCommandBitAndIsCountedByReason) {
  // 1.5 s of standing in whole-body control (walk behaviour, no command), once quiet, once
  // under 32 bad datagrams per cycle (32 kHz, 4x the per-cycle budget, so the queue grows and
  // the budget caps every cycle's cost).
  std::vector<hal::CommandFrame> quiet;
  {
    Rig r("walk", 3.2);
    while (!r.runner.finished()) {
      r.runner.Tick();
      quiet.push_back(r.runner.last_commands());
    }
  }
  Rig r("walk", 3.2);
  const auto garbage = Garbage(r.key);
  std::size_t g = 0, sent = 0, k = 0;
  bool identical = true;
  while (!r.runner.finished()) {
    if (r.runner.time_s() > 1.0) {
      for (int i = 0; i < 32; ++i, ++sent) {
        if (r.op_link.Send(garbage[g].data(), std::max<std::size_t>(1, garbage[g].size())) != Status::kOk) break;
        g = (g + 1) % garbage.size();
      }
    }
    r.runner.Tick();
    const hal::CommandFrame& c = r.runner.last_commands();
    ASSERT_LT(k, quiet.size());
    for (std::size_t j = 0; j < c.num_joints; ++j) {
      const hal::JointCommand& a = c.joints[j];
      const hal::JointCommand& b = quiet[k].joints[j];
      identical = identical && a.q_rad == b.q_rad && a.qd_radps == b.qd_radps && a.kp_Nm_per_rad == b.kp_Nm_per_rad &&
                  a.kd_Nms_per_rad == b.kd_Nms_per_rad && a.tau_ff_Nm == b.tau_ff_Nm;
    }
    ++k;
  }
  EXPECT_TRUE(identical) << "a rejected datagram changed a command";
  const op::ChannelStats& s = r.channel().stats();
  std::printf("flood: %zu datagrams sent, %llu taken, %llu rejected, %llu over-budget cycles\n", sent,
              static_cast<unsigned long long>(s.datagrams), static_cast<unsigned long long>(s.rejected),
              static_cast<unsigned long long>(s.over_budget_cycles));
  EXPECT_GT(s.datagrams, 10000u);
  EXPECT_EQ(s.rejected, s.datagrams);  // every datagram taken was rejected and counted once
  EXPECT_EQ(s.authenticated, 0u);
  EXPECT_GT(s.over_budget_cycles, 1000u);
  for (op::RejectReason why : {op::RejectReason::kBadMac, op::RejectReason::kBadType, op::RejectReason::kTooShort,
                               op::RejectReason::kBadLength}) {
    EXPECT_GT(s.rejects[static_cast<std::size_t>(why)], 0u) << op::RejectReasonName(why);
  }
  EXPECT_EQ(r.channel().state(), op::ChannelState::kNoOperator);
  EXPECT_FALSE(r.runner.runtime().safety().tripped());
}

}  // namespace
}  // namespace fw::sim
