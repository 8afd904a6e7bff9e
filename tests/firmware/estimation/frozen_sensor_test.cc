// frozen_sensor_test.cc: the stuck-sensor detector on synthetic samples: a repeating IMU is frozen
// only when the pelvis turned relative to a sole in contact, a repeating foot F/T only when the
// other foot's load moved; a still robot with an ideal sensor, a sole in the air, stale samples
// and a small load change are not freezes; a changed sample ends the verdict.
#include "firmware/estimation/frozen_sensor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace fw::estimation {
namespace {

hal::ImuMeasurement Imu(double gyro_x) {
  hal::ImuMeasurement m;
  m.quat_wxyz = {1.0, 0.0, 0.0, 0.0};
  m.gyro_radps = {gyro_x, 0.0, 0.0};
  m.accel_mps2 = {0.0, 0.0, 9.81};
  m.freshness.valid = true;
  m.freshness.stale = false;
  return m;
}

hal::WrenchMeasurement Wrench(double fz) {
  hal::WrenchMeasurement w;
  w.force_N = {0.0, 0.0, fz};
  w.freshness.valid = true;
  w.freshness.stale = false;
  return w;
}

// Sole orientation in pelvis axes after the pelvis turned by angle_rad about x.
Mat3 SoleInBase(double angle_rad) { return Mat3(Eigen::AngleAxisd(-angle_rad, Vec3::UnitX())); }

struct Inputs {
  hal::ImuMeasurement imu = Imu(0.1);
  std::array<hal::WrenchMeasurement, 2> feet{{Wrench(850.0), Wrench(850.0)}};
  std::array<Mat3, 2> soles{{Mat3::Identity(), Mat3::Identity()}};
  ContactState contact = ContactState::kDouble;
};

TEST(FrozenSensor, RepeatingImuWhileThePelvisTurnsOverAStanceSoleIsFrozen) {
  const FrozenSensorLimits limits;
  FrozenSensorDetector d;
  Inputs in;
  int frozen_at = -1;
  for (int k = 0; k < 200 && frozen_at < 0; ++k) {
    // The pelvis turns at 0.5 rad/s (0.0005 rad per tick); the IMU repeats its first sample.
    in.soles[0] = in.soles[1] = SoleInBase(0.0005 * k);
    d.Update(in.imu, in.feet, in.soles, in.contact, limits);
    if (d.imu_frozen()) frozen_at = k;
  }
  // 0.02 rad are turned after 40 ticks (more than min_repeats 20): frozen at the tick that passes
  // it (40 or 41 with the rounding of the angle).
  EXPECT_GE(frozen_at, 40);
  EXPECT_LE(frozen_at, 41);
  EXPECT_EQ(d.imu_freezes(), 1u);
  EXPECT_TRUE(d.ImuSampleFrozen(in.imu));
  EXPECT_FALSE(d.ImuSampleFrozen(Imu(0.2))) << "only the frozen sample is rejected";
  // A new value ends the verdict.
  d.Update(Imu(0.2), in.feet, in.soles, in.contact, limits);
  EXPECT_FALSE(d.imu_frozen());
  EXPECT_FALSE(d.ImuSampleFrozen(in.imu));
}

TEST(FrozenSensor, AnIdealImuOnAStillRobotRepeatsWithoutBeingFrozen) {
  FrozenSensorDetector d;
  Inputs in;
  for (int k = 0; k < 10000; ++k) {
    in.soles[0] = in.soles[1] = SoleInBase(1e-4 * std::sin(0.01 * k));  // quantisation-sized sway
    d.Update(in.imu, in.feet, in.soles, in.contact, FrozenSensorLimits{});
  }
  EXPECT_FALSE(d.imu_frozen());
  EXPECT_EQ(d.imu_freezes(), 0u);
}

TEST(FrozenSensor, ASoleInTheAirIsNoWitnessAndTheReferenceRestartsAtContact) {
  FrozenSensorDetector d;
  Inputs in;
  in.contact = ContactState::kNone;
  for (int k = 0; k < 100; ++k) {
    in.soles[0] = in.soles[1] = SoleInBase(0.001 * k);  // 0.1 rad: a swing leg moving
    d.Update(in.imu, in.feet, in.soles, in.contact, FrozenSensorLimits{});
  }
  EXPECT_FALSE(d.imu_frozen());
  // The left sole lands: its reference starts at the landing, so the 0.1 rad before do not count.
  in.contact = ContactState::kLeft;
  for (int k = 0; k < 15; ++k) {
    in.soles[0] = SoleInBase(0.1 + 0.001 * k);
    d.Update(in.imu, in.feet, in.soles, in.contact, FrozenSensorLimits{});
  }
  EXPECT_FALSE(d.imu_frozen()) << "0.014 rad since the landing";
  for (int k = 15; k < 30; ++k) {
    in.soles[0] = SoleInBase(0.1 + 0.001 * k);
    d.Update(in.imu, in.feet, in.soles, in.contact, FrozenSensorLimits{});
  }
  EXPECT_TRUE(d.imu_frozen()) << "0.029 rad since the landing";
}

TEST(FrozenSensor, StaleSamplesAreNotRepeats) {
  FrozenSensorDetector d;
  Inputs in;
  d.Update(in.imu, in.feet, in.soles, in.contact, FrozenSensorLimits{});
  in.imu.freshness.stale = true;  // the sensor stopped sending: the freshness check's case
  for (int k = 1; k < 200; ++k) {
    in.soles[0] = in.soles[1] = SoleInBase(0.001 * k);
    d.Update(in.imu, in.feet, in.soles, in.contact, FrozenSensorLimits{});
  }
  EXPECT_FALSE(d.imu_frozen());
}

TEST(FrozenSensor, RepeatingFootForceIsFrozenOnlyWhenTheOtherFootsLoadMoved) {
  const FrozenSensorLimits limits;
  FrozenSensorDetector small, large;
  Inputs in;
  // Left F/T stuck at 850 N; the right foot's load moves by 100 N (sway) or 800 N (weight transfer).
  for (int k = 0; k <= 100; ++k) {
    in.feet[1] = Wrench(850.0 + 100.0 * k / 100.0);
    small.Update(in.imu, in.feet, in.soles, in.contact, limits);
    in.feet[1] = Wrench(850.0 - 800.0 * k / 100.0);
    large.Update(in.imu, in.feet, in.soles, in.contact, limits);
  }
  EXPECT_FALSE(small.foot_frozen(0));
  EXPECT_TRUE(large.foot_frozen(0));
  EXPECT_FALSE(large.foot_frozen(1)) << "the moving foot's own sample changes every tick";
  EXPECT_EQ(large.foot_freezes(0), 1u);
  EXPECT_TRUE(large.FootSampleFrozen(0, in.feet[0]));
  EXPECT_FALSE(large.FootSampleFrozen(0, Wrench(851.0)));
}

TEST(FrozenSensor, NaNSamplesNeverCompareEqual) {
  hal::ImuMeasurement a = Imu(std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(SameImuSample(a, a));
  hal::WrenchMeasurement w = Wrench(std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(SameWrenchSample(w, w));
  EXPECT_TRUE(SameWrenchSample(Wrench(1.0), Wrench(1.0)));
}

}  // namespace
}  // namespace fw::estimation
