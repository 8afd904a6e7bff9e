// sensor_codec_test.cc: byte-exact IMU and foot F/T frames (expected bytes worked out by hand
// from the layouts in drivers/README.md: value / LSB, rounded, as big-endian 16-bit two's
// complement).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "drivers/foot_ft_codec.h"
#include "drivers/imu_codec.h"

namespace fw::drivers {
namespace {

TEST(ImuCodec, FrameBytesMatchHandComputedVector) {
  ImuSample s;
  s.sequence = 0x2A;
  s.sample_time_us = 0x1234;
  s.quat_wxyz = {1.0, 0.0, 0.0, 0.0};
  s.gyro_radps = {0.1, -0.2, 1.5};      // 100, -200, 1500 mrad/s
  s.accel_mps2 = {-1.0, 0.5, 9.8};      // -250, 125, 2450 x 4 mm/s^2
  std::array<std::uint8_t, kImuFrameLen> b{};
  ASSERT_EQ(EncodeImuFrame(s, &b), Status::kOk);
  const std::array<std::uint8_t, 24> expected = {
      0x2A, 0x01, 0x12, 0x34,                          // sequence, status (valid), time
      0x7F, 0xFF, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // qw = 32767/32767, qx = qy = qz = 0
      0x00, 0x64, 0xFF, 0x38, 0x05, 0xDC,              // gyro
      0xFF, 0x06, 0x00, 0x7D, 0x09, 0x92};             // accel
  EXPECT_EQ(b, expected);
}

TEST(ImuCodec, RoundTripRenormalisesTheQuaternion) {
  ImuSample s;
  const double h = std::sqrt(0.5);  // 90 deg about z: 0.70711 * 32767 = 23169.8 -> 0x5A82
  s.quat_wxyz = {h, 0.0, 0.0, h};
  s.gyro_radps = {0.0123, 0.0, -32.0};
  s.accel_mps2 = {0.0, 0.0, 9.80665};
  std::array<std::uint8_t, kImuFrameLen> b{};
  ASSERT_EQ(EncodeImuFrame(s, &b), Status::kOk);
  EXPECT_EQ(b[4], 0x5A);
  EXPECT_EQ(b[5], 0x82);
  EXPECT_EQ(b[10], 0x5A);
  EXPECT_EQ(b[11], 0x82);
  ImuSample d;
  std::uint8_t status = 0;
  ASSERT_EQ(DecodeImuFrame(b.data(), kImuFrameLen, &d, &status), Status::kOk);
  EXPECT_EQ(status, kImuStatusOrientationValid);
  const double n = std::sqrt(d.quat_wxyz[0] * d.quat_wxyz[0] + d.quat_wxyz[3] * d.quat_wxyz[3]);
  EXPECT_NEAR(n, 1.0, 1e-15);
  EXPECT_NEAR(d.quat_wxyz[0], h, 2e-5) << "half an LSB of 1/32767";
  EXPECT_NEAR(d.gyro_radps[0], 0.0123, 0.5e-3);
  EXPECT_NEAR(d.gyro_radps[2], -32.0, 0.5e-3);
  EXPECT_NEAR(d.accel_mps2[2], 9.80665, 2e-3);
}

TEST(ImuCodec, ClampsFlagsAndRejectsBadFrames) {
  ImuSample s;
  s.gyro_radps = {40.0, 0.0, 0.0};     // beyond +-32.767 rad/s
  s.accel_mps2 = {0.0, -200.0, 0.0};   // beyond +-131 m/s^2
  std::array<std::uint8_t, kImuFrameLen> b{};
  ASSERT_EQ(EncodeImuFrame(s, &b), Status::kOk);
  EXPECT_EQ(b[1], kImuStatusOrientationValid | kImuStatusGyroClamped | kImuStatusAccelClamped);
  EXPECT_EQ(b[12], 0x7F);
  EXPECT_EQ(b[13], 0xFF);
  s.quat_wxyz[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(EncodeImuFrame(s, &b), Status::kInvalidInput);
  EXPECT_EQ(b[1] & kImuStatusOrientationValid, 0);
  ImuSample d;
  EXPECT_EQ(DecodeImuFrame(b.data(), 16, &d, nullptr), Status::kParseError);
  std::array<std::uint8_t, kImuFrameLen> zeros{};
  EXPECT_EQ(DecodeImuFrame(zeros.data(), kImuFrameLen, &d, nullptr), Status::kParseError)
      << "a zero quaternion is not a rotation";
}

TEST(FootFtCodec, FrameBytesMatchHandComputedVector) {
  FootFtSample s;
  s.sequence = 7;
  s.sample_time_us = 0xBEEF;
  s.force_N = {10.0, -20.5, 850.0};    // 40, -82, 3400 x 0.25 N
  s.torque_Nm = {1.5, -3.0, 0.1};      // 75, -150, 5 x 0.02 Nm
  std::array<std::uint8_t, kFootFtFrameLen> b{};
  ASSERT_EQ(EncodeFootFtFrame(s, &b), Status::kOk);
  const std::array<std::uint8_t, 16> expected = {0x07, 0x01, 0xBE, 0xEF, 0x00, 0x28, 0xFF, 0xAE,
                                                 0x0D, 0x48, 0x00, 0x4B, 0xFF, 0x6A, 0x00, 0x05};
  EXPECT_EQ(b, expected);
  FootFtSample d;
  std::uint8_t status = 0;
  ASSERT_EQ(DecodeFootFtFrame(b.data(), kFootFtFrameLen, &d, &status), Status::kOk);
  EXPECT_EQ(status, kFootFtStatusValid);
  EXPECT_EQ(d.sequence, 7);
  EXPECT_EQ(d.sample_time_us, 0xBEEF);
  EXPECT_DOUBLE_EQ(d.force_N[1], -20.5);
  EXPECT_DOUBLE_EQ(d.force_N[2], 850.0);
  EXPECT_NEAR(d.torque_Nm[2], 0.1, 1e-12);
}

TEST(FootFtCodec, ClampsFlagsAndRejectsBadInput) {
  FootFtSample s;
  s.force_N = {0.0, 0.0, 10000.0};
  std::array<std::uint8_t, kFootFtFrameLen> b{};
  ASSERT_EQ(EncodeFootFtFrame(s, &b), Status::kOk);
  EXPECT_EQ(b[1], kFootFtStatusValid | kFootFtStatusForceClamped);
  EXPECT_EQ(b[8], 0x7F);
  EXPECT_EQ(b[9], 0xFF);
  s.torque_Nm[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(EncodeFootFtFrame(s, &b), Status::kInvalidInput);
  EXPECT_EQ(b[1] & kFootFtStatusValid, 0);
  FootFtSample d;
  EXPECT_EQ(DecodeFootFtFrame(b.data(), 8, &d, nullptr), Status::kParseError);
}

}  // namespace
}  // namespace fw::drivers
