// sensors_test.cc: the simulated IMU and foot F/T sensors as the driver codecs decode them:
// sequence numbers, sample time, the IMU's low-pass against its closed form, seeded noise, and
// the wire and value faults (silent, NaN, stuck, clamp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "drivers/foot_ft_codec.h"
#include "drivers/imu_codec.h"
#include "sim_host/devices/foot_ft.h"
#include "sim_host/devices/imu.h"
#include "sim_host/devices/still_plants.h"
#include "tests/sim_host/devices/test_plants.h"

namespace fw::sim::devices {
namespace {

constexpr double kDt = 1e-3;

drivers::DeviceWiring SensorWiring(drivers::DeviceKind kind, std::uint16_t id) {
  drivers::DeviceWiring d;
  d.name = kind == drivers::DeviceKind::kImu ? "imu" : "l_foot_ft";
  d.kind = kind;
  d.can_id = id;
  return d;
}

SensorConfig Imu(const SensorNoise& noise = SensorNoise{}.Scaled(0.0), std::uint64_t seed = 1) {
  SensorConfig c;
  c.wiring = SensorWiring(drivers::DeviceKind::kImu, 0x10);
  c.bus = testing::kFdBus;
  c.noise = noise;
  c.seed = seed;
  return c;
}

SensorConfig Ft() {
  SensorConfig c;
  c.wiring = SensorWiring(drivers::DeviceKind::kFootFt, 0x20);
  c.bus = testing::kFdBus;
  return c;
}

// A source whose values the test sets.
class ScriptedImu final : public ImuSource {
 public:
  ImuTruth Sample(double) override { return truth; }
  ImuTruth truth;
};

struct DecodedImu {
  drivers::ImuSample s;
  std::uint8_t status = 0;
  Status decode = Status::kOk;
};
DecodedImu DecodeImu(const hal::CanFrame& f) {
  DecodedImu d;
  d.decode = drivers::DecodeImuFrame(f.data.data(), f.len, &d.s, &d.status);
  return d;
}
struct DecodedFt {
  drivers::FootFtSample s;
  std::uint8_t status = 0;
};
DecodedFt DecodeFt(const hal::CanFrame& f) {
  DecodedFt d;
  EXPECT_EQ(drivers::DecodeFootFtFrame(f.data.data(), f.len, &d.s, &d.status), Status::kOk);
  return d;
}

TEST(ImuDevice, FramesCarryTheSourceNumberedFromOneWithTheSensorClock) {
  StillImu still;
  ImuDevice imu(Imu(), &still);
  hal::CanFrame f;
  ASSERT_TRUE(imu.Sample(1 * hal::kNsPerMs, kDt, &f));
  EXPECT_EQ(f.id, 0x10u);
  EXPECT_EQ(f.len, drivers::kImuFrameLen);
  EXPECT_TRUE(f.fd());
  EXPECT_TRUE(f.brs()) << "8 Mbit/s data phase";
  EXPECT_EQ(DecodeImu(f).s.sequence, 1);
  ASSERT_TRUE(imu.Sample(70 * hal::kNsPerMs, kDt, &f));
  const DecodedImu d = DecodeImu(f);
  ASSERT_EQ(d.decode, Status::kOk);
  EXPECT_EQ(d.s.sequence, 2);
  EXPECT_EQ(d.s.sample_time_us, (70000 & 0xFFFF)) << "low 16 bits of the microsecond clock";
  EXPECT_NE(d.status & drivers::kImuStatusOrientationValid, 0);
  EXPECT_NEAR(d.s.quat_wxyz[0], 1.0, 1e-12);
  EXPECT_NEAR(d.s.accel_mps2[2], 9.81, drivers::kImuAccelLsb_mps2);
  EXPECT_NEAR(d.s.gyro_radps[0], 0.0, drivers::kImuGyroLsb_radps);
  for (int k = 0; k < 300; ++k) imu.Sample(0, kDt, &f);
  EXPECT_EQ(DecodeImu(f).s.sequence, (302 % 256)) << "wraps at 256";
}

TEST(ImuDevice, RateAndAccelerationPassAFirstOrderLowPass) {
  ScriptedImu src;
  SensorNoise n = SensorNoise{}.Scaled(0.0);
  n.imu_bandwidth_Hz = 50.0;
  ImuDevice imu(Imu(n), &src);
  hal::CanFrame f;
  imu.Sample(0, kDt, &f);  // starts the filter at 0
  src.truth.gyro_radps = Vec3(2.0, 0.0, 0.0);
  const double alpha = kDt / (kDt + 1.0 / (2.0 * M_PI * 50.0));
  for (int k = 1; k <= 20; ++k) {
    imu.Sample(0, kDt, &f);
    // Step response of y += alpha (x - y): x (1 - (1 - alpha)^k).
    EXPECT_NEAR(imu.last_sample().gyro_radps[0], 2.0 * (1.0 - std::pow(1.0 - alpha, k)), 1e-12)
        << k;
  }
}

TEST(ImuDevice, NoiseAndBiasAreSeededAndHaveTheirStandardDeviation) {
  StillImu still;
  const SensorNoise n = SensorNoise{}.Scaled(10.0);  // gyro noise 0.02 rad/s: 20 LSB
  ImuDevice a(Imu(n, 7), &still), b(Imu(n, 7), &still), c(Imu(n, 8), &still);
  hal::CanFrame fa, fb, fc;
  int same_as_c = 0;
  double sum = 0.0, sum2 = 0.0;
  constexpr int kN = 4000;
  for (int k = 0; k < kN; ++k) {
    a.Sample(0, kDt, &fa);
    b.Sample(0, kDt, &fb);
    c.Sample(0, kDt, &fc);
    ASSERT_EQ(std::memcmp(fa.data.data(), fb.data.data(), fa.len), 0) << "same seed, same frames";
    same_as_c += std::memcmp(fa.data.data(), fc.data.data(), fa.len) == 0 ? 1 : 0;
    const double g = a.last_sample().gyro_radps[1];
    sum += g;
    sum2 += g * g;
  }
  EXPECT_LT(same_as_c, 10);
  const double mean = sum / kN;
  const double sd = std::sqrt(sum2 / kN - mean * mean);
  EXPECT_NEAR(sd, n.gyro_noise_radps, 0.1 * n.gyro_noise_radps);
  EXPECT_LT(std::fabs(mean), 5.0 * n.gyro_bias_radps) << "a bias of the stated size";
  EXPECT_GT(std::fabs(mean), 0.0);
}

TEST(ImuDevice, SilentSensorKeepsNumberingItsSamples) {
  StillImu still;
  ImuDevice imu(Imu(), &still);
  hal::CanFrame f;
  ASSERT_TRUE(imu.Sample(0, kDt, &f));
  SensorFaults silent;
  silent.wire.silent = true;
  ASSERT_TRUE(imu.SetFaults(silent));
  EXPECT_FALSE(imu.Sample(0, kDt, &f));
  EXPECT_FALSE(imu.Sample(0, kDt, &f));
  ASSERT_TRUE(imu.SetFaults(SensorFaults{}));
  ASSERT_TRUE(imu.Sample(0, kDt, &f));
  EXPECT_EQ(DecodeImu(f).s.sequence, 4) << "two samples never sent";
  EXPECT_EQ(imu.fault_counters().silenced, 2u);
}

TEST(ImuDevice, ValueFaultsNaNStuckAndClamp) {
  ScriptedImu src;
  src.truth.gyro_radps = Vec3(0.5, -0.25, 0.0);
  src.truth.specific_force_mps2 = Vec3(0.0, 0.0, 9.81);
  SensorNoise n = SensorNoise{}.Scaled(0.0);
  n.imu_bandwidth_Hz = 0.0;  // no filter: the values follow the source at once
  ImuDevice imu(Imu(n), &src);
  hal::CanFrame f;
  imu.Sample(0, kDt, &f);

  SensorFaults fault;
  fault.value = SensorValueFault::kNaN;
  ASSERT_TRUE(imu.SetFaults(fault));
  ASSERT_TRUE(imu.Sample(0, kDt, &f));
  DecodedImu d = DecodeImu(f);
  ASSERT_EQ(d.decode, Status::kOk);
  EXPECT_EQ(d.status & drivers::kImuStatusOrientationValid, 0)
      << "NaN: the codec marks the frame invalid";

  fault.value = SensorValueFault::kNone;
  ASSERT_TRUE(imu.SetFaults(fault));
  imu.Sample(0, kDt, &f);
  fault.value = SensorValueFault::kStuck;
  ASSERT_TRUE(imu.SetFaults(fault));
  src.truth.gyro_radps = Vec3(3.0, 3.0, 3.0);
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(imu.Sample(0, kDt, &f));
    d = DecodeImu(f);
    EXPECT_NEAR(d.s.gyro_radps[0], 0.5, drivers::kImuGyroLsb_radps) << "stuck at the last value";
    EXPECT_NEAR(d.s.gyro_radps[1], -0.25, drivers::kImuGyroLsb_radps);
  }
  EXPECT_EQ(d.s.sequence, 6) << "while the sequence advances";

  fault.value = SensorValueFault::kClamp;
  ASSERT_TRUE(imu.SetFaults(fault));
  src.truth.gyro_radps = Vec3(0.5, -0.25, 0.0);
  imu.Sample(0, kDt, &f);
  d = DecodeImu(f);
  EXPECT_NE(d.status & drivers::kImuStatusGyroClamped, 0);
  EXPECT_NE(d.status & drivers::kImuStatusAccelClamped, 0);
  EXPECT_NEAR(d.s.gyro_radps[0], 32767 * drivers::kImuGyroLsb_radps, 1e-9)
      << "railed in the sign of the truth";
  EXPECT_NEAR(d.s.gyro_radps[1], -32767 * drivers::kImuGyroLsb_radps, 1e-9);
  EXPECT_NEAR(d.s.accel_mps2[2], 32767 * drivers::kImuAccelLsb_mps2, 1e-9);

  ASSERT_TRUE(imu.SetFaults(SensorFaults{}));
  imu.Sample(0, kDt, &f);
  EXPECT_NEAR(DecodeImu(f).s.gyro_radps[0], 0.5, drivers::kImuGyroLsb_radps)
      << "back to the live values";
}

TEST(FootFtDevice, FramesCarryTheWrenchAndTheFaults) {
  SoleWrench w;
  w.force_N = Vec3(10.0, -20.0, 850.0);
  w.torque_Nm = Vec3(1.0, -2.0, 0.5);
  ConstantWrench load(w);
  FootFtDevice ft(Ft(), &load);
  hal::CanFrame f;
  ASSERT_TRUE(ft.Sample(3 * hal::kNsPerMs, &f));
  EXPECT_EQ(f.id, 0x20u);
  EXPECT_EQ(f.len, drivers::kFootFtFrameLen);
  DecodedFt d = DecodeFt(f);
  EXPECT_EQ(d.s.sequence, 1);
  EXPECT_EQ(d.s.sample_time_us, 3000);
  EXPECT_NE(d.status & drivers::kFootFtStatusValid, 0);
  EXPECT_NEAR(d.s.force_N[2], 850.0, 0.5 * drivers::kFootFtForceLsb_N);
  EXPECT_NEAR(d.s.torque_Nm[1], -2.0, 0.5 * drivers::kFootFtTorqueLsb_Nm);

  SensorFaults fault;
  fault.value = SensorValueFault::kNaN;
  ASSERT_TRUE(ft.SetFaults(fault));
  ft.Sample(0, &f);
  EXPECT_EQ(DecodeFt(f).status & drivers::kFootFtStatusValid, 0) << "NaN: sent invalid";

  fault.value = SensorValueFault::kClamp;
  ASSERT_TRUE(ft.SetFaults(fault));
  ft.Sample(0, &f);
  d = DecodeFt(f);
  EXPECT_NE(d.status & drivers::kFootFtStatusForceClamped, 0);
  EXPECT_NE(d.status & drivers::kFootFtStatusTorqueClamped, 0);
  EXPECT_NEAR(d.s.force_N[1], -32767 * drivers::kFootFtForceLsb_N, 1e-9);

  fault.value = SensorValueFault::kStuck;
  fault.wire.drop_rate = 1.0;
  ASSERT_TRUE(ft.SetFaults(fault));
  EXPECT_FALSE(ft.Sample(0, &f)) << "drop rate 1: nothing arrives";
  EXPECT_EQ(ft.fault_counters().dropped, 1u);
  fault.wire.drop_rate = 0.0;
  ASSERT_TRUE(ft.SetFaults(fault));
  ASSERT_TRUE(ft.Sample(0, &f));
  EXPECT_NEAR(DecodeFt(f).s.force_N[1], -32767 * drivers::kFootFtForceLsb_N, 1e-9)
      << "stuck at the last sample taken (the railed one)";
  EXPECT_EQ(DecodeFt(f).s.sequence, 5);
}

}  // namespace
}  // namespace fw::sim::devices
