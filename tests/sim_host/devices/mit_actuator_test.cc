// mit_actuator_test.cc: the simulated MIT actuator on a scripted joint: motor mode, the
// implicit and explicit law against their formulas, one-tick latency, encoder quantisation and
// set-zero, one reply per frame, and the wire faults (silent, drop rate, corrupt).
#include "sim_host/devices/mit_actuator.h"

#include <gtest/gtest.h>

#include <bitset>
#include <cmath>
#include <limits>

#include "tests/sim_host/devices/test_plants.h"

namespace fw::sim::devices {
namespace {

using testing::ActuatorWiring;
using testing::CommandFrame;
using testing::Decoded;
using testing::ScriptedJoint;
using testing::SpecialFrame;
using Drive = ScriptedJoint::Drive;

constexpr double kH = 1e-3;  // one physics step per 1 ms tick

MitActuatorConfig Config(bool implicit_law = true, int latency = 0, int encoder_bits = 0) {
  MitActuatorConfig c;
  c.wiring = ActuatorWiring(5);
  c.bus = testing::kFdBus;
  c.reply_id = 0;
  c.effort_limit_Nm = 30.0;
  c.implicit_law = implicit_law;
  c.latency_ticks = latency;
  c.encoder_bits = encoder_bits;
  return c;
}

// One tick: the frames, BeginTick, one step, the replies (returned).
FrameOutbox Tick(MitActuator& a, std::initializer_list<hal::CanFrame> frames) {
  for (const hal::CanFrame& f : frames) a.Receive(f);
  a.BeginTick();
  a.BeforeStep(kH);
  a.AfterStep();
  FrameOutbox out;
  a.Reply(kH, &out);
  return out;
}

const drivers::MitRanges& Ranges() {
  static const drivers::MitRanges r = ActuatorWiring(5).ranges;
  return r;
}
hal::CanFrame Enter() { return SpecialFrame(5, drivers::MitFrameKind::kEnterMotorMode, Ranges()); }
hal::CanFrame Exit() { return SpecialFrame(5, drivers::MitFrameKind::kExitMotorMode, Ranges()); }
hal::CanFrame Cmd(double q, double kp, double kd = 2.0, double tau = 0.0) {
  return CommandFrame(5, hal::JointCommand{q, 0.0, kp, kd, tau}, Ranges());
}

TEST(MitActuator, ModeFramesActAtTheNextTickAndMotorModeStartsLimp) {
  ScriptedJoint j;
  j.q_rad = 0.2;
  MitActuator a(Config(), &j);
  Tick(a, {Cmd(0.5, 100.0)});
  EXPECT_FALSE(a.motor_on());
  EXPECT_EQ(j.drive, Drive::kTorque);
  EXPECT_EQ(j.tau_Nm, 0.0) << "out of motor mode: no torque";

  a.Receive(Enter());
  EXPECT_FALSE(a.motor_on()) << "a mode frame acts at the next BeginTick";
  a.BeginTick();
  EXPECT_TRUE(a.motor_on());
  a.BeforeStep(kH);
  EXPECT_EQ(j.drive, Drive::kTorque);
  EXPECT_EQ(j.tau_Nm, 0.0) << "the command received out of motor mode is not kept";

  const hal::CanFrame cmd = Cmd(0.5, 100.0, 2.0, 1.5);
  const hal::JointCommand c = Decoded(cmd, Ranges());
  Tick(a, {cmd});
  ASSERT_EQ(j.drive, Drive::kImplicit);
  const double gain = c.kd_Nms_per_rad + kH * c.kp_Nm_per_rad;
  EXPECT_DOUBLE_EQ(j.gain_Nms, gain);
  EXPECT_DOUBLE_EQ(
      j.v_target_radps,
      (c.kp_Nm_per_rad * (c.q_rad - 0.2) + c.kd_Nms_per_rad * c.qd_radps + c.tau_ff_Nm) / gain);
  EXPECT_EQ(j.max_Nm, 30.0);
  j.applied_implicit_Nm = 12.5;
  a.AfterStep();
  EXPECT_EQ(a.applied_torque_Nm(), 12.5) << "the torque is the plant's, after the step";

  j.drive = Drive::kNone;
  Tick(a, {});
  EXPECT_EQ(j.drive, Drive::kImplicit) << "the active command stays until the next one";

  Tick(a, {Exit()});
  EXPECT_FALSE(a.motor_on());
  EXPECT_EQ(j.drive, Drive::kTorque);
  EXPECT_EQ(j.tau_Nm, 0.0);
  Tick(a, {Enter()});
  EXPECT_EQ(j.drive, Drive::kTorque) << "re-entering motor mode is limp until a new command";
  EXPECT_EQ(j.tau_Nm, 0.0);
}

TEST(MitActuator, ExplicitLawUsesTheStartOfStepStateAndSaturates) {
  ScriptedJoint j;
  j.q_rad = 0.1;
  MitActuator a(Config(/*implicit_law=*/false), &j);
  Tick(a, {Enter()});
  const hal::CanFrame cmd = Cmd(0.3, 50.0, 4.0, -1.0);
  const hal::JointCommand c = Decoded(cmd, Ranges());
  a.Receive(cmd);
  a.BeginTick();
  j.q_rad = 0.1005;  // moved since the last step: encoder velocity 0.5 rad/s
  a.BeforeStep(kH);
  ASSERT_EQ(j.drive, Drive::kTorque);
  const double qd = (0.1005 - 0.1) / kH;
  EXPECT_DOUBLE_EQ(j.tau_Nm, c.kp_Nm_per_rad * (c.q_rad - 0.1005) +
                                 c.kd_Nms_per_rad * (c.qd_radps - qd) + c.tau_ff_Nm);
  a.AfterStep();
  EXPECT_EQ(a.applied_torque_Nm(), j.tau_Nm);

  Tick(a, {Cmd(10.0, 1000.0)});
  EXPECT_EQ(j.tau_Nm, 30.0) << "saturated at the effort limit";
  Tick(a, {Cmd(-10.0, 1000.0)});
  EXPECT_EQ(j.tau_Nm, -30.0);
}

TEST(MitActuator, OneTickLatencyDelaysCommandsButNotModeFrames) {
  ScriptedJoint j;
  MitActuator a(Config(true, /*latency=*/1), &j);
  Tick(a, {Enter()});
  EXPECT_TRUE(a.motor_on()) << "mode frames are not delayed";
  const hal::CanFrame first = Cmd(0.4, 100.0), second = Cmd(-0.4, 100.0);
  Tick(a, {first});
  EXPECT_EQ(j.drive, Drive::kTorque) << "the first command is not active yet";
  Tick(a, {second});
  ASSERT_EQ(j.drive, Drive::kImplicit);
  EXPECT_DOUBLE_EQ(a.active_command().q_rad, Decoded(first, Ranges()).q_rad);
  Tick(a, {});
  EXPECT_DOUBLE_EQ(a.active_command().q_rad, Decoded(second, Ranges()).q_rad);
}

TEST(MitActuator, ThreeTickLatencyActsThreeTicksLaterInOrder) {
  ScriptedJoint j;
  MitActuator a(Config(true, /*latency=*/3), &j);
  Tick(a, {Enter()});
  const hal::CanFrame c1 = Cmd(0.1, 100.0), c2 = Cmd(0.2, 100.0), c3 = Cmd(0.3, 100.0);
  Tick(a, {c1});
  Tick(a, {c2});
  Tick(a, {c3});
  EXPECT_EQ(j.drive, Drive::kTorque) << "nothing active three ticks after the first command";
  Tick(a, {});
  ASSERT_EQ(j.drive, Drive::kImplicit);
  EXPECT_DOUBLE_EQ(a.active_command().q_rad, Decoded(c1, Ranges()).q_rad);
  Tick(a, {});
  EXPECT_DOUBLE_EQ(a.active_command().q_rad, Decoded(c2, Ranges()).q_rad);
  Tick(a, {});
  EXPECT_DOUBLE_EQ(a.active_command().q_rad, Decoded(c3, Ranges()).q_rad);
  Tick(a, {});
  EXPECT_DOUBLE_EQ(a.active_command().q_rad, Decoded(c3, Ranges()).q_rad) << "the last command stays active";
}

TEST(MitActuator, EncoderQuantisesAndSetZeroMakesThePresentPositionZero) {
  ScriptedJoint j;
  j.q_rad = 0.3;
  MitActuator a(Config(true, 0, /*encoder_bits=*/12), &j);
  const double lsb = 2.0 * M_PI / 4096.0;
  FrameOutbox out = Tick(a, {Exit()});
  const double q0 = std::nearbyint(0.3 / lsb) * lsb;
  EXPECT_DOUBLE_EQ(a.q_rad(), q0);
  EXPECT_NE(a.q_rad(), 0.3);
  ASSERT_EQ(out.size(), 1u);
  drivers::MitReply r;
  ASSERT_EQ(drivers::DecodeMitReply(out.frames()[0].data.data(), out.frames()[0].len, Ranges(), &r),
            Status::kOk);
  EXPECT_NEAR(r.q_rad, q0, 0.5 * 25.0 / 65535.0 + 1e-12);

  Tick(a, {SpecialFrame(5, drivers::MitFrameKind::kSetZero, Ranges())});
  EXPECT_EQ(a.q_rad(), 0.0);
  j.q_rad = 0.32;
  out = Tick(a, {Exit()});
  const double q1 = std::nearbyint(0.32 / lsb) * lsb - q0;
  EXPECT_DOUBLE_EQ(a.q_rad(), q1);
  ASSERT_EQ(drivers::DecodeMitReply(out.frames()[0].data.data(), out.frames()[0].len, Ranges(), &r),
            Status::kOk);
  EXPECT_NEAR(r.qd_radps, q1 / kH, 0.5 * 60.0 / 4095.0 + 1e-9)
      << "velocity: encoder difference over the tick";
}

TEST(MitActuator, AnswersEveryFrameAddressedToItOnce) {
  ScriptedJoint j;
  MitActuatorConfig cfg = Config();
  cfg.reply_id = 0x7;
  MitActuator a(cfg, &j);
  EXPECT_EQ(a.Receive(Enter()), FrameUse::kAccepted);
  EXPECT_EQ(a.Receive(Cmd(0.1, 10.0)), FrameUse::kAccepted);
  EXPECT_EQ(a.Receive(Cmd(0.2, 10.0)), FrameUse::kAccepted);
  EXPECT_EQ(a.Receive(drivers::FrameForBus(testing::kFdBus, 5, 5)), FrameUse::kMalformed);
  EXPECT_EQ(a.Receive(SpecialFrame(6, drivers::MitFrameKind::kEnterMotorMode, Ranges())),
            FrameUse::kNotAddressed);
  hal::CanFrame extended = Enter();
  extended.flags |= hal::kCanFlagExtended;
  EXPECT_EQ(a.Receive(extended), FrameUse::kNotAddressed);
  a.BeginTick();
  FrameOutbox out;
  a.Reply(kH, &out);
  ASSERT_EQ(out.size(), 3u) << "three accepted frames, three replies; none for the malformed one";
  for (const hal::CanFrame& f : out.frames()) {
    EXPECT_EQ(f.id, 0x7u);
    EXPECT_EQ(f.len, drivers::kMitReplyLen);
    EXPECT_TRUE(f.fd());
    EXPECT_EQ(f.data[0], 5) << "byte 0: the actuator id";
  }
  EXPECT_DOUBLE_EQ(a.last_command().q_rad, Decoded(Cmd(0.2, 10.0), Ranges()).q_rad)
      << "the later command wins";
  EXPECT_EQ(a.frames_received(), 3u);
  EXPECT_EQ(a.bad_frames(), 1u);
  out.Clear();
  a.Reply(kH, &out);
  EXPECT_EQ(out.size(), 0u) << "replies are owed once";

  cfg.bus = testing::kClassicBus;
  MitActuator classic(cfg, &j);
  out = Tick(classic, {Enter()});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out.frames()[0].fd()) << "a classic bus gets classic replies";
}

TEST(MitActuator, SilentActuatorObeysWithoutAnswering) {
  ScriptedJoint j;
  MitActuator a(Config(), &j);
  WireFaults silent;
  silent.silent = true;
  ASSERT_TRUE(a.SetFaults(silent));
  EXPECT_EQ(Tick(a, {Enter()}).size(), 0u);
  EXPECT_EQ(Tick(a, {Cmd(0.3, 100.0)}).size(), 0u);
  EXPECT_EQ(j.drive, Drive::kImplicit) << "it still runs the law";
  EXPECT_EQ(a.fault_counters().silenced, 2u);
  ASSERT_TRUE(a.SetFaults(WireFaults{}));
  EXPECT_EQ(Tick(a, {Cmd(0.3, 100.0)}).size(), 1u);
}

TEST(MitActuator, DropRateLosesThatShareOfRepliesReproduciblyPerSeed) {
  ScriptedJoint j;
  MitActuatorConfig cfg = Config();
  cfg.fault_seed = 42;
  MitActuator a(cfg, &j), twin(cfg, &j);
  cfg.fault_seed = 43;
  MitActuator other(cfg, &j);
  WireFaults drop;
  drop.drop_rate = 0.25;
  ASSERT_TRUE(a.SetFaults(drop) && twin.SetFaults(drop) && other.SetFaults(drop));
  constexpr int kTicks = 4000;
  int sent = 0, same_as_twin = 0, same_as_other = 0;
  for (int k = 0; k < kTicks; ++k) {
    const std::size_t n = Tick(a, {Exit()}).size();
    sent += static_cast<int>(n);
    same_as_twin += Tick(twin, {Exit()}).size() == n ? 1 : 0;
    same_as_other += Tick(other, {Exit()}).size() == n ? 1 : 0;
  }
  // Binomial(4000, 0.75): mean 3000, standard deviation 27; 5 sigma either way.
  EXPECT_NEAR(sent, 3000, 137);
  EXPECT_EQ(a.fault_counters().dropped, static_cast<std::uint64_t>(kTicks - sent));
  EXPECT_EQ(same_as_twin, kTicks) << "same seed, same losses";
  EXPECT_LT(same_as_other, kTicks - 200) << "another seed, other losses";
}

TEST(MitActuator, CorruptFlipsExactlyOnePayloadBit) {
  ScriptedJoint j;
  j.q_rad = 0.7;
  MitActuator a(Config(), &j), clean(Config(), &j);
  WireFaults corrupt;
  corrupt.corrupt_rate = 1.0;
  ASSERT_TRUE(a.SetFaults(corrupt));
  for (int k = 0; k < 200; ++k) {
    const FrameOutbox bad = Tick(a, {Exit()});
    const FrameOutbox good = Tick(clean, {Exit()});
    ASSERT_EQ(bad.size(), 1u);
    int flipped = 0;
    for (std::size_t b = 0; b < drivers::kMitReplyLen; ++b) {
      flipped += static_cast<int>(
          std::bitset<8>(bad.frames()[0].data[b] ^ good.frames()[0].data[b]).count());
    }
    EXPECT_EQ(flipped, 1) << "tick " << k;
    EXPECT_EQ(bad.frames()[0].len, good.frames()[0].len);
  }
  EXPECT_EQ(a.fault_counters().corrupted, 200u);
}

TEST(MitActuator, RejectsRatesOutsideZeroToOneAndBadConfigurations) {
  ScriptedJoint j;
  MitActuator a(Config(), &j);
  for (double rate : {-0.1, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    WireFaults f;
    f.drop_rate = rate;
    EXPECT_FALSE(a.SetFaults(f)) << rate;
    f.drop_rate = 0.0;
    f.corrupt_rate = rate;
    EXPECT_FALSE(a.SetFaults(f)) << rate;
  }
  EXPECT_EQ(a.faults().drop_rate, 0.0) << "faults unchanged";

  EXPECT_EQ(CheckMitActuatorConfig(Config()), "");
  MitActuatorConfig c = Config();
  c.wiring.can_id = 0;
  EXPECT_NE(CheckMitActuatorConfig(c), "");
  c = Config();
  c.effort_limit_Nm = 0.0;
  EXPECT_NE(CheckMitActuatorConfig(c), "");
  c.effort_limit_Nm = std::numeric_limits<double>::infinity();
  EXPECT_NE(CheckMitActuatorConfig(c), "");
  c = Config();
  c.latency_ticks = 9;  // above kMaxLatencyTicks
  EXPECT_NE(CheckMitActuatorConfig(c), "");
  c.latency_ticks = -1;
  EXPECT_NE(CheckMitActuatorConfig(c), "");
  c = Config();
  c.encoder_bits = 53;
  EXPECT_NE(CheckMitActuatorConfig(c), "");
}

}  // namespace
}  // namespace fw::sim::devices
