// operator_message_test.cc: the operator message layout (round trips, byte order, the tag over
// header and payload) and every framing and value rejection of VerifyFrame / DecodeCommand.
#include "firmware/operator/operator_message.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/firmware/operator/operator_fakes.h"

namespace fw::op {
namespace {

using testing::Encode;
using testing::Make;
using testing::TestKey;

RejectReason Check(const std::vector<std::uint8_t>& b, const HmacKey& key, Command* out) {
  Frame f;
  const RejectReason r = VerifyFrame(b.data(), b.size(), key, &f);
  if (r != RejectReason::kNone) return r;
  return DecodeCommand(f, out);
}

TEST(OperatorMessage, WalkVelocityRoundTripsWithLittleEndianHeader) {
  const HmacKey key = TestKey();
  Command c = Make(MessageType::kWalkVelocity, 0x0102030405060708ull);
  c.vx_mps = 0.4;
  c.vy_mps = -0.1;
  c.wz_radps = 0.2;
  c.step_time_s = 0.8;
  c.distance_m = 3.0;
  const std::vector<std::uint8_t> b = Encode(c, key);
  ASSERT_EQ(b.size(), kHeaderBytes + kWalkVelocityPayloadBytes + kMacBytes);
  EXPECT_EQ(b[0], 'F');
  EXPECT_EQ(b[3], 'P');
  EXPECT_EQ(b[4], kProtocolVersion);
  EXPECT_EQ(b[5], 3);
  EXPECT_EQ(b[6], 40);
  EXPECT_EQ(b[7], 0);
  EXPECT_EQ(b[8], 0x08);  // sequence, least significant byte first
  EXPECT_EQ(b[15], 0x01);
  Command d;
  ASSERT_EQ(Check(b, key, &d), RejectReason::kNone);
  EXPECT_EQ(d.seq, c.seq);
  EXPECT_EQ(d.vx_mps, 0.4);
  EXPECT_EQ(d.vy_mps, -0.1);
  EXPECT_EQ(d.wz_radps, 0.2);
  EXPECT_EQ(d.step_time_s, 0.8);
  EXPECT_EQ(d.distance_m, 3.0);
}

TEST(OperatorMessage, FootstepsAndReachRoundTrip) {
  const HmacKey key = TestKey();
  Command c = Make(MessageType::kFootsteps, 5);
  c.num_steps = 3;
  for (int i = 0; i < 3; ++i) c.steps[i] = WireFootstep{0.3 * i, i % 2 ? -0.1 : 0.1, 0.0, 0.05 * i, std::uint8_t(i % 2), 0.7};
  Command d;
  ASSERT_EQ(Check(Encode(c, key), key, &d), RejectReason::kNone);
  ASSERT_EQ(d.num_steps, 3);
  EXPECT_EQ(d.steps[2].x_m, 0.6);
  EXPECT_EQ(d.steps[1].side, 1);
  EXPECT_EQ(d.steps[2].duration_s, 0.7);

  Command r = Make(MessageType::kReach, 6);
  r.reach.hand = 1;
  r.reach.track_orientation = true;
  r.reach.pos_m = {0.5, -0.3, 1.1};
  r.reach.quat_wxyz = {std::sqrt(0.5), 0.0, std::sqrt(0.5), 0.0};
  r.reach.duration_s = 1.5;
  ASSERT_EQ(Check(Encode(r, key), key, &d), RejectReason::kNone);
  EXPECT_EQ(d.reach.hand, 1);
  EXPECT_TRUE(d.reach.track_orientation);
  EXPECT_EQ(d.reach.pos_m[2], 1.1);
  EXPECT_EQ(d.reach.quat_wxyz[2], std::sqrt(0.5));
}

TEST(OperatorMessage, StatusRoundTrips) {
  const HmacKey key = TestKey();
  StatusReport s;
  s.cycle = 1234;
  s.t_ns = 1234000000;
  s.channel_state = 3;
  s.estimate_valid = true;
  s.pelvis_pos_m = {0.1, 0.2, 0.85};
  s.counters[7] = 99;
  std::uint8_t b[kMaxMessageBytes];
  std::size_t n = 0;
  ASSERT_EQ(EncodeStatus(s, 77, key, b, sizeof b, &n), Status::kOk);
  EXPECT_EQ(n, kHeaderBytes + kStatusPayloadBytes + kMacBytes);
  Frame f;
  ASSERT_EQ(VerifyFrame(b, n, key, &f), RejectReason::kNone);
  EXPECT_EQ(f.seq, 77u);
  Command c;
  EXPECT_EQ(DecodeCommand(f, &c), RejectReason::kBadType);  // a status is never a command
  StatusReport d;
  ASSERT_EQ(DecodeStatus(f, &d), RejectReason::kNone);
  EXPECT_EQ(d.cycle, 1234u);
  EXPECT_EQ(d.channel_state, 3);
  EXPECT_TRUE(d.estimate_valid);
  EXPECT_EQ(d.pelvis_pos_m[2], 0.85);
  EXPECT_EQ(d.counters[7], 99u);
}

TEST(OperatorMessage, FramingRejectionsNameTheirReason) {
  const HmacKey key = TestKey();
  const std::vector<std::uint8_t> good = Encode(Make(MessageType::kHeartbeat, 9), key);
  Command d;
  ASSERT_EQ(Check(good, key, &d), RejectReason::kNone);
  EXPECT_EQ(Check({}, key, &d), RejectReason::kTooShort);
  EXPECT_EQ(Check(std::vector<std::uint8_t>(good.begin(), good.end() - 1), key, &d), RejectReason::kTooShort);
  EXPECT_EQ(Check(std::vector<std::uint8_t>(kMaxMessageBytes + 1, 0), key, &d), RejectReason::kTooLong);
  auto bad = good;
  bad[0] = 'X';
  EXPECT_EQ(Check(bad, key, &d), RejectReason::kBadMagic);
  bad = good;
  bad[4] = 2;
  EXPECT_EQ(Check(bad, key, &d), RejectReason::kBadVersion);
  bad = good;
  bad[5] = 9;
  EXPECT_EQ(Check(bad, key, &d), RejectReason::kBadType);
  bad = good;
  bad[6] = 1;
  EXPECT_EQ(Check(bad, key, &d), RejectReason::kBadLength);
  bad = good;
  bad.push_back(0);
  EXPECT_EQ(Check(bad, key, &d), RejectReason::kBadLength);
  // Any single bit flipped in the sequence or the tag breaks the tag.
  for (std::size_t byte : {8u, 15u, 16u, 47u}) {
    bad = good;
    bad[byte] ^= 0x10;
    EXPECT_EQ(Check(bad, key, &d), RejectReason::kBadMac) << byte;
  }
  EXPECT_EQ(Check(good, TestKey(0x11), &d), RejectReason::kBadMac);  // another key
  EXPECT_EQ(Check(good, HmacKey{}, &d), RejectReason::kBadMac);      // no key
}

TEST(OperatorMessage, AuthenticValuesOutsideTheirDomainAreRejected) {
  const HmacKey key = TestKey();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Command d;
  Command c = Make(MessageType::kWalkVelocity, 1);
  c.vx_mps = nan;
  EXPECT_TRUE(Encode(c, key).empty());  // the encoder refuses what the decoder would
  // Hand-sealed bad values (as an authentic but buggy sender would send them).
  auto seal = [&](std::vector<std::uint8_t> b) {
    HmacSha256(key, b.data(), b.size() - kMacBytes, b.data() + b.size() - kMacBytes);
    return b;
  };
  c.vx_mps = 0.1;
  auto b = Encode(c, key);
  std::uint64_t inf_bits = 0x7ff0000000000000ull;
  for (int i = 0; i < 8; ++i) b[kHeaderBytes + 16 + i] = static_cast<std::uint8_t>(inf_bits >> (8 * i));
  EXPECT_EQ(Check(seal(b), key, &d), RejectReason::kBadValue);
  b = Encode(c, key);
  b[kHeaderBytes + 31] = 0xbf;  // step time negative (sign bit)
  b[kHeaderBytes + 30] = 0xf0;
  EXPECT_EQ(Check(seal(b), key, &d), RejectReason::kBadValue);

  Command f = Make(MessageType::kFootsteps, 2);
  f.num_steps = 1;
  b = Encode(f, key);
  ASSERT_FALSE(b.empty());
  b[kHeaderBytes] = 0;  // no steps
  EXPECT_EQ(Check(seal(b), key, &d), RejectReason::kBadValue);
  b[kHeaderBytes] = kMaxWireFootsteps + 1;
  EXPECT_EQ(Check(seal(b), key, &d), RejectReason::kBadValue);
  b = Encode(f, key);
  b[kHeaderBytes + 8 + 32] = 2;  // side neither left nor right
  EXPECT_EQ(Check(seal(b), key, &d), RejectReason::kBadValue);
  b = Encode(f, key);
  b[kHeaderBytes + 8 + kWireFootstepBytes + 3] = 1;  // an unused step not zero
  EXPECT_EQ(Check(seal(b), key, &d), RejectReason::kBadValue);
  b = Encode(f, key);
  b[kHeaderBytes + 3] = 1;  // padding
  EXPECT_EQ(Check(seal(b), key, &d), RejectReason::kBadValue);

  Command r = Make(MessageType::kReach, 3);
  b = Encode(r, key);
  ASSERT_FALSE(b.empty());
  b[kHeaderBytes] = 2;  // hand
  EXPECT_EQ(Check(seal(b), key, &d), RejectReason::kBadValue);
  r.reach.quat_wxyz = {0.9, 0.0, 0.0, 0.0};  // not unit
  EXPECT_TRUE(Encode(r, key).empty());
}

}  // namespace
}  // namespace fw::op
