// plausibility_test.cc: the drivers refuse values a device can never mean: the 16-bit code
// 0x8000 the sensor frames never send, sensor samples with a clamped bit, actuator replies at an
// end code; each is counted and leaves the device stale instead of feeding the controller.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <memory>

#include "drivers/actuator_bank.h"
#include "drivers/fixed_point.h"
#include "drivers/foot_ft_codec.h"
#include "drivers/imu_codec.h"
#include "drivers/mit_protocol.h"
#include "drivers/sensor_receivers.h"
#include "drivers/wiring.h"
#include "hal/sim/sim_can_network.h"

namespace fw::drivers {
namespace {

std::array<std::uint8_t, kImuFrameLen> GoodImuBytes(std::uint8_t sequence) {
  ImuSample s;
  s.sequence = sequence;
  s.gyro_radps = {0.1, -0.2, 0.3};
  s.accel_mps2 = {0.0, 0.0, 9.81};
  std::array<std::uint8_t, kImuFrameLen> b{};
  EXPECT_EQ(EncodeImuFrame(s, &b), Status::kOk);
  return b;
}

std::array<std::uint8_t, kFootFtFrameLen> GoodFtBytes(std::uint8_t sequence) {
  FootFtSample s;
  s.sequence = sequence;
  s.force_N = {1.0, 2.0, 800.0};
  std::array<std::uint8_t, kFootFtFrameLen> b{};
  EXPECT_EQ(EncodeFootFtFrame(s, &b), Status::kOk);
  return b;
}

// Every 16-bit field of both sensor frames, one at a time, set to 0x8000 (-32768): before the
// fix the IMU decoded it to -32.768 rad/s or -131.072 m/s^2 and the F/T to -8192 N, outside the
// documented +-32.767 / +-131.068 / +-8191.75 ranges, as valid data.
TEST(SensorPlausibility, TheNeverSentCode0x8000IsAParseError) {
  for (int field = 0; field < 10; ++field) {
    std::array<std::uint8_t, kImuFrameLen> b = GoodImuBytes(1);
    b[4 + 2 * field] = 0x80;
    b[5 + 2 * field] = 0x00;
    ImuSample d;
    d.gyro_radps = {7.0, 7.0, 7.0};
    EXPECT_EQ(DecodeImuFrame(b.data(), kImuFrameLen, &d, nullptr), Status::kParseError) << "IMU field " << field;
    EXPECT_EQ(d.gyro_radps[0], 7.0) << "*out is unchanged";
  }
  for (int field = 0; field < 6; ++field) {
    std::array<std::uint8_t, kFootFtFrameLen> b = GoodFtBytes(1);
    b[4 + 2 * field] = 0x80;
    b[5 + 2 * field] = 0x00;
    FootFtSample d;
    EXPECT_EQ(DecodeFootFtFrame(b.data(), kFootFtFrameLen, &d, nullptr), Status::kParseError)
        << "F/T field " << field;
  }
  // The extreme codes that are sent (+-32767) still decode.
  std::array<std::uint8_t, kFootFtFrameLen> b = GoodFtBytes(1);
  b[8] = 0x80;
  b[9] = 0x01;
  FootFtSample d;
  ASSERT_EQ(DecodeFootFtFrame(b.data(), kFootFtFrameLen, &d, nullptr), Status::kOk);
  EXPECT_DOUBLE_EQ(d.force_N[2], -8191.75);
}

struct SensorRig {
  SensorRig() { EXPECT_EQ(rx.Init(DefaultWiring()), Status::kOk); }
  const DeviceWiring& Device(DeviceKind kind, int foot) const {
    for (const DeviceWiring& d : DefaultWiring().devices) {
      if (d.kind == kind && (kind != DeviceKind::kFootFt || d.foot == foot)) return d;
    }
    ADD_FAILURE() << "no such device in the default wiring";
    return DefaultWiring().devices[0];
  }
  template <std::size_t N>
  void Feed(const DeviceWiring& d, const std::array<std::uint8_t, N>& bytes) {
    hal::CanFrame f = FrameForBus(DefaultWiring().buses[d.bus], d.can_id, static_cast<std::uint8_t>(N));
    std::memcpy(f.data.data(), bytes.data(), N);
    EXPECT_TRUE(rx.Consume(d.bus, f));
  }
  SensorReceivers rx;
};

// Before the fix only the valid bit was checked: a gyro at its clamp (32.767 rad/s) reached the
// controller as a fresh, valid sample.
TEST(SensorPlausibility, ClampedSamplesAreCountedAndNotUsed) {
  SensorRig rig;
  const DeviceWiring& imu = rig.Device(DeviceKind::kImu, 0);
  const DeviceWiring& left = rig.Device(DeviceKind::kFootFt, hal::kLeftFoot);
  rig.Feed(imu, GoodImuBytes(1));
  rig.Feed(left, GoodFtBytes(1));
  rig.rx.EndCycle();
  hal::SensorFrame s;
  rig.rx.Fill(&s);
  ASSERT_FALSE(s.imu.freshness.stale);
  ASSERT_FALSE(s.foot_wrench[hal::kLeftFoot].freshness.stale);
  const double gyro_before = s.imu.gyro_radps[0];

  ImuSample spin;
  spin.sequence = 2;
  spin.gyro_radps = {40.0, 0.0, 0.0};  // beyond the frame's +-32.767 rad/s: sent clamped
  std::array<std::uint8_t, kImuFrameLen> clamped_imu{};
  ASSERT_EQ(EncodeImuFrame(spin, &clamped_imu), Status::kOk);
  ASSERT_NE(clamped_imu[1] & kImuStatusGyroClamped, 0);
  FootFtSample stomp;
  stomp.sequence = 2;
  stomp.force_N = {0.0, 0.0, 9000.0};  // beyond +-8191.75 N
  std::array<std::uint8_t, kFootFtFrameLen> clamped_ft{};
  ASSERT_EQ(EncodeFootFtFrame(stomp, &clamped_ft), Status::kOk);
  rig.Feed(imu, clamped_imu);
  rig.Feed(left, clamped_ft);
  rig.rx.EndCycle();
  rig.rx.Fill(&s);
  EXPECT_TRUE(s.imu.freshness.stale);
  EXPECT_EQ(s.imu.gyro_radps[0], gyro_before) << "the clamped gyro value must not be used";
  EXPECT_TRUE(s.foot_wrench[hal::kLeftFoot].freshness.stale);
  EXPECT_DOUBLE_EQ(s.foot_wrench[hal::kLeftFoot].force_N[2], 800.0);
  EXPECT_EQ(rig.rx.counters().clamped, 2u);
  EXPECT_EQ(rig.rx.counters().frames, 2u);
  // An unclamped frame makes them fresh again.
  rig.Feed(imu, GoodImuBytes(3));
  rig.rx.EndCycle();
  rig.rx.Fill(&s);
  EXPECT_FALSE(s.imu.freshness.stale);
}

TEST(ActuatorPlausibility, RepliesAtAnEndCodeAreCountedAndLeaveTheJointStale) {
  const Wiring& w = DefaultWiring();
  auto net = std::make_unique<hal::sim::SimCanNetwork>(w.buses.size(), nullptr);
  std::array<hal::CanBus*, hal::kMaxBuses> ports{};
  for (std::size_t b = 0; b < w.buses.size(); ++b) {
    ports[b] = net->Port(static_cast<hal::BusId>(b), hal::sim::Side::kController);
  }
  const std::array<const char*, 1> joints = {"l_leg_kny"};
  const DeviceWiring& knee = w.devices[static_cast<std::size_t>(FindDevice(w, "l_leg_kny", DeviceKind::kActuator))];
  auto bank = std::make_unique<ActuatorBank>();
  ASSERT_EQ(bank->Init(w, std::span<hal::CanBus* const>(ports.data(), w.buses.size()), joints), Status::kOk);
  auto reply = [&](double q, double qd) {
    std::array<std::uint8_t, kMitReplyLen> p{};
    EXPECT_EQ(EncodeMitReply(MitReply{static_cast<std::uint8_t>(knee.can_id), q, qd, 5.0}, knee.ranges, &p), Status::kOk);
    hal::CanFrame f = FrameForBus(w.buses[knee.bus], w.reply_id, kMitReplyLen);
    std::memcpy(f.data.data(), p.data(), p.size());
    net->Port(knee.bus, hal::sim::Side::kDevices)->Send(std::span<const hal::CanFrame>(&f, 1));
    return bank->ReceiveReplies(nullptr);
  };
  ASSERT_EQ(reply(0.4, 1.0), Status::kOk);
  EXPECT_FALSE(bank->joint(0).freshness.stale);
  EXPECT_NEAR(bank->joint(0).q_rad, 0.4, 1e-3);
  // Beyond the +-12.5 rad position range and the velocity range: the codes clamp to their ends.
  const double cases[][2] = {{1e6, 0.0}, {-1e6, 0.0}, {0.4, 1e4}, {0.4, -1e4}};
  for (const auto& c : cases) {
    EXPECT_EQ(reply(c[0], c[1]), Status::kOk);
    EXPECT_TRUE(bank->joint(0).freshness.stale) << "q " << c[0] << " qd " << c[1];
    EXPECT_NEAR(bank->joint(0).q_rad, 0.4, 1e-3) << "the last good value stays";
  }
  EXPECT_EQ(bank->counters().saturated_replies, 4u);
  EXPECT_EQ(bank->counters().replies, 1u);
  std::array<std::uint8_t, kMitReplyLen> peak{};
  EXPECT_EQ(EncodeMitReply(MitReply{1, 0.0, 0.0, 1e4}, knee.ranges, &peak), Status::kOk);  // torque at its peak
  EXPECT_FALSE(MitReplySaturated(peak.data()));
}

}  // namespace
}  // namespace fw::drivers
