// mit_protocol_test.cc: byte-exact MIT mini-cheetah frames. The expected bytes were computed
// with an independent formulation (Python: the 64-bit word p<<48|v<<36|kp<<24|kd<<12|t and
// 48-bit word id<<40|p<<24|v<<12|t with exact decimal arithmetic, round half to even).
#include "drivers/mit_protocol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace fw::drivers {
namespace {

using Bytes8 = MitPayload;
using Bytes6 = std::array<std::uint8_t, 6>;

// The mini-cheetah actuator's published ranges (MIT Cheetah-Software, motor firmware).
MitRanges MiniCheetah() { return MitRanges{}; }
MitRanges T900() {
  MitRanges r;
  r.qd_min_radps = -30.0;
  r.qd_max_radps = 30.0;
  r.kp_max_Nm_per_rad = 10000.0;
  r.kd_max_Nms_per_rad = 300.0;
  r.tau_min_Nm = -900.0;
  r.tau_max_Nm = 900.0;
  return r;
}
hal::JointCommand Cmd(double q, double qd, double kp, double kd, double tau) {
  return hal::JointCommand{q, qd, kp, kd, tau};
}

TEST(MitProtocol, CommandBytesMatchReferenceVectors) {
  struct Case {
    hal::JointCommand cmd;
    MitRanges ranges;
    Bytes8 bytes;
  };
  const Case cases[] = {
      {Cmd(0, 0, 0, 0, 0), MiniCheetah(), {0x80, 0x00, 0x80, 0x00, 0x00, 0x00, 0x08, 0x00}},
      {Cmd(1.0, -2.0, 100.0, 1.0, 3.0), MiniCheetah(), {0x8A, 0x3D, 0x7C, 0x03, 0x33, 0x33, 0x39, 0x55}},
      {Cmd(-12.5, -65, 0, 0, -18), MiniCheetah(), {0, 0, 0, 0, 0, 0, 0, 0}},
      {Cmd(0.6, 0.25, 3000, 60, -120.5), T900(), {0x86, 0x24, 0x81, 0x14, 0xCC, 0x33, 0x36, 0xED}},
  };
  for (const Case& c : cases) {
    Bytes8 out{};
    EXPECT_EQ(EncodeMitCommand(c.cmd, c.ranges, &out), Status::kOk);
    EXPECT_EQ(out, c.bytes);
  }
}

TEST(MitProtocol, SaturatedCommandClampsBelowTheMaximumAndNeverLooksSpecial) {
  Bytes8 out{};
  EXPECT_EQ(EncodeMitCommand(Cmd(99, 99, 9999, 99, 99), MiniCheetah(), &out), Status::kOk);
  const Bytes8 expected = {0xFF, 0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
  EXPECT_EQ(out, expected);
  for (MitFrameKind kind : {MitFrameKind::kEnterMotorMode, MitFrameKind::kExitMotorMode, MitFrameKind::kSetZero}) {
    EXPECT_NE(out, EncodeMitSpecial(kind, MiniCheetah()));
  }
  MitDecodedCommand decoded;
  ASSERT_EQ(DecodeMitCommand(out.data(), 8, MiniCheetah(), &decoded), Status::kOk);
  EXPECT_EQ(decoded.kind, MitFrameKind::kCommand);
  // One position code below 12.5 rad: 12.5 - 25/65535.
  EXPECT_NEAR(decoded.cmd.q_rad, 12.5 - 25.0 / 65535.0, 1e-12);
}

TEST(MitProtocol, SpecialFramesAreTheMiniCheetahBytes) {
  const Bytes8 enter = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFC};
  const Bytes8 exit = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFD};
  const Bytes8 zero = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFE};
  EXPECT_EQ(EncodeMitSpecial(MitFrameKind::kEnterMotorMode, MiniCheetah()), enter);
  EXPECT_EQ(EncodeMitSpecial(MitFrameKind::kExitMotorMode, MiniCheetah()), exit);
  EXPECT_EQ(EncodeMitSpecial(MitFrameKind::kSetZero, MiniCheetah()), zero);
  MitDecodedCommand d;
  ASSERT_EQ(DecodeMitCommand(enter.data(), 8, MiniCheetah(), &d), Status::kOk);
  EXPECT_EQ(d.kind, MitFrameKind::kEnterMotorMode);
  ASSERT_EQ(DecodeMitCommand(exit.data(), 8, MiniCheetah(), &d), Status::kOk);
  EXPECT_EQ(d.kind, MitFrameKind::kExitMotorMode);
  ASSERT_EQ(DecodeMitCommand(zero.data(), 8, MiniCheetah(), &d), Status::kOk);
  EXPECT_EQ(d.kind, MitFrameKind::kSetZero);
  // FF..FF (not produced by the encoder) is an ordinary command.
  const Bytes8 all = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
  ASSERT_EQ(DecodeMitCommand(all.data(), 8, MiniCheetah(), &d), Status::kOk);
  EXPECT_EQ(d.kind, MitFrameKind::kCommand);
}

TEST(MitProtocol, CommandRoundTripIsWithinHalfACode) {
  const MitRanges r = T900();
  const hal::JointCommand c = Cmd(-0.83, 4.2, 1234.5, 17.25, 333.3);
  Bytes8 bytes{};
  ASSERT_EQ(EncodeMitCommand(c, r, &bytes), Status::kOk);
  MitDecodedCommand d;
  ASSERT_EQ(DecodeMitCommand(bytes.data(), 8, r, &d), Status::kOk);
  EXPECT_NEAR(d.cmd.q_rad, c.q_rad, 0.5 * 25.0 / 65535.0 + 1e-12);
  EXPECT_NEAR(d.cmd.qd_radps, c.qd_radps, 0.5 * 60.0 / 4095.0 + 1e-12);
  EXPECT_NEAR(d.cmd.kp_Nm_per_rad, c.kp_Nm_per_rad, 0.5 * 10000.0 / 4095.0 + 1e-9);
  EXPECT_NEAR(d.cmd.kd_Nms_per_rad, c.kd_Nms_per_rad, 0.5 * 300.0 / 4095.0 + 1e-12);
  EXPECT_NEAR(d.cmd.tau_ff_Nm, c.tau_ff_Nm, 0.5 * 1800.0 / 4095.0 + 1e-9);
}

TEST(MitProtocol, NonFiniteCommandGivesTheLimpFrame) {
  Bytes8 out{};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(EncodeMitCommand(Cmd(0.1, 0, 100, 1, nan), MiniCheetah(), &out), Status::kInvalidInput);
  MitDecodedCommand d;
  ASSERT_EQ(DecodeMitCommand(out.data(), 8, MiniCheetah(), &d), Status::kOk);
  EXPECT_EQ(d.cmd.kp_Nm_per_rad, 0.0);
  EXPECT_EQ(d.cmd.kd_Nms_per_rad, 0.0);
  EXPECT_NEAR(d.cmd.tau_ff_Nm, 0.0, 18.0 / 4095.0) << "zero torque within one code";
  EXPECT_EQ(EncodeMitSpecial(MitFrameKind::kCommand, MiniCheetah()), out);
}

TEST(MitProtocol, ReplyBytesMatchReferenceVectors) {
  struct Case {
    MitReply reply;
    MitRanges ranges;
    Bytes6 bytes;
  };
  const Case cases[] = {
      {MitReply{7, 0.0, 0.0, 0.0}, MiniCheetah(), {0x07, 0x80, 0x00, 0x80, 0x08, 0x00}},
      {MitReply{3, 1.0, -2.0, 3.0}, MiniCheetah(), {0x03, 0x8A, 0x3D, 0x7C, 0x09, 0x55}},
      {MitReply{5, 0.6, -1.5, 450.0}, T900(), {0x05, 0x86, 0x24, 0x79, 0x9B, 0xFF}},
      {MitReply{1, 50, -50, -1000}, T900(), {0x01, 0xFF, 0xFF, 0x00, 0x00, 0x00}},
  };
  for (const Case& c : cases) {
    Bytes6 out{};
    EXPECT_EQ(EncodeMitReply(c.reply, c.ranges, &out), Status::kOk);
    EXPECT_EQ(out, c.bytes);
    MitReply back;
    ASSERT_EQ(DecodeMitReply(c.bytes.data(), 6, c.ranges, &back), Status::kOk);
    EXPECT_EQ(back.actuator_id, c.reply.actuator_id);
  }
  MitReply back;
  const Bytes6 b = {0x05, 0x86, 0x24, 0x79, 0x9B, 0xFF};
  ASSERT_EQ(DecodeMitReply(b.data(), 6, T900(), &back), Status::kOk);
  EXPECT_NEAR(back.q_rad, 0.6, 0.5 * 25.0 / 65535.0);
  EXPECT_NEAR(back.qd_radps, -1.5, 0.5 * 60.0 / 4095.0);
  EXPECT_NEAR(back.tau_Nm, 450.0, 0.5 * 1800.0 / 4095.0);
}

TEST(MitProtocol, WrongLengthsAreParseErrors) {
  const Bytes8 b{};
  MitReply r;
  MitDecodedCommand c;
  EXPECT_EQ(DecodeMitReply(b.data(), 5, MiniCheetah(), &r), Status::kParseError);
  EXPECT_EQ(DecodeMitReply(b.data(), 8, MiniCheetah(), &r), Status::kParseError);
  EXPECT_EQ(DecodeMitCommand(b.data(), 6, MiniCheetah(), &c), Status::kParseError);
}

}  // namespace
}  // namespace fw::drivers
