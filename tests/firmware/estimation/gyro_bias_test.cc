// gyro_bias_test.cc: the gyro bias estimator on synthetic stance: a swaying pelvis over planted
// feet (the kinematics explain the sway exactly, so the bias comes out exact), held while moving,
// a slipping foot restarting the window, bad inputs and configurations.
#include "firmware/estimation/gyro_bias.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace fw::estimation {
namespace {

constexpr double kDt = 1e-3;

Mat3 Exp(const Vec3& w) {
  const double a = w.norm();
  return a > 0.0 ? Mat3(Eigen::AngleAxisd(a, w / a)) : Mat3::Identity();
}

// Pelvis rotation about a fixed axis, 0.02 rad at 0.7 Hz (a balance sway), at tick k.
Vec3 Sway(int k) { return 0.02 * std::sin(2.0 * M_PI * 0.7 * k * kDt) * Vec3(0.6, 0.8, 0.0); }

struct Feed {
  Vec3 bias = Vec3(0.004, -0.003, 0.002);
  Mat3 left_world = Exp(Vec3(0.0, 0.0, 0.1)), right_world = Exp(Vec3(0.0, 0.0, -0.1));
  // Tick k: the gyro reads the mean rate over the tick plus the bias; the soles in base axes.
  void At(int k, Vec3* gyro, std::array<Mat3, 2>* soles) const {
    *gyro = (Sway(k) - Sway(k - 1)) / kDt + bias;
    const Mat3 pelvis = Exp(Sway(k));
    (*soles)[0] = pelvis.transpose() * left_world;
    (*soles)[1] = pelvis.transpose() * right_world;
  }
};

TEST(GyroBias, SwayOverPlantedFeetGivesTheBiasExactly) {
  GyroBiasEstimator e;
  ASSERT_EQ(e.Configure(GyroBiasConfig{}), Status::kOk);
  const Feed feed;
  Vec3 gyro;
  std::array<Mat3, 2> soles;
  const Mat3 imu_in_base = Exp(Vec3(0.0, 0.0, M_PI / 2));
  for (int k = 1; k <= 2400; ++k) {
    feed.At(k, &gyro, &soles);
    e.Update(gyro, soles, true, 0.1, kDt, imu_in_base);
    if (k < 2400) {
      EXPECT_FALSE(e.output().valid) << "valid after settle 0.5 s + window 2 s";
    }
  }
  feed.At(2401, &gyro, &soles);
  for (int k = 2401; k <= 3000; ++k) {
    feed.At(k, &gyro, &soles);
    e.Update(gyro, soles, true, 0.1, kDt, imu_in_base);
  }
  const GyroBiasOutput& o = e.output();
  ASSERT_TRUE(o.valid);
  EXPECT_TRUE(o.still);
  EXPECT_EQ(o.windows, 1u);
  EXPECT_LT((o.bias_base_radps - feed.bias).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((o.bias_imu_radps - imu_in_base.transpose() * feed.bias).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(GyroBias, HeldWhileMovingAndRestartedAfterASlip) {
  GyroBiasEstimator e;
  ASSERT_EQ(e.Configure(GyroBiasConfig{}), Status::kOk);
  Feed feed;
  Vec3 gyro;
  std::array<Mat3, 2> soles;
  int k = 1;
  for (; k <= 3000; ++k) {
    feed.At(k, &gyro, &soles);
    e.Update(gyro, soles, true, 0.1, kDt, Mat3::Identity());
  }
  const Vec3 held = e.output().bias_base_radps;
  // Single support, fast joints, a fast turn: each ends the window and holds the estimate.
  feed.At(k, &gyro, &soles);
  e.Update(gyro, soles, false, 0.1, kDt, Mat3::Identity());
  EXPECT_FALSE(e.output().still);
  e.Update(gyro, soles, true, 2.0, kDt, Mat3::Identity());
  e.Update(Vec3(0.0, 0.0, 1.0), soles, true, 0.1, kDt, Mat3::Identity());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  e.Update(Vec3(nan, 0.0, 0.0), soles, true, 0.1, kDt, Mat3::Identity());
  EXPECT_FALSE(e.output().still);
  EXPECT_EQ(e.output().bias_base_radps, held);
  EXPECT_TRUE(e.output().valid);

  // A new window with a different bias, but the left foot slips 0.3 rad in yaw 1 s in (mean over the soles 0.15 > 0.1 rad): the
  // window restarts (windows 3: the first, this one, the one after the slip).
  feed.bias = Vec3(-0.01, 0.0, 0.0);
  for (int i = 0; i < 1500; ++i, ++k) {
    feed.At(k, &gyro, &soles);
    e.Update(gyro, soles, true, 0.1, kDt, Mat3::Identity());
  }
  EXPECT_EQ(e.output().windows, 2u);
  feed.left_world = Exp(Vec3(0.0, 0.0, 0.3)) * feed.left_world;
  feed.At(k, &gyro, &soles);
  e.Update(gyro, soles, true, 0.1, kDt, Mat3::Identity());
  EXPECT_FALSE(e.output().still);
  EXPECT_EQ(e.output().bias_base_radps, held) << "a window shorter than 2 s gave no estimate";
  for (int i = 0; i < 3000; ++i, ++k) {
    feed.At(k, &gyro, &soles);
    e.Update(gyro, soles, true, 0.1, kDt, Mat3::Identity());
  }
  EXPECT_EQ(e.output().windows, 3u);
  EXPECT_LT((e.output().bias_base_radps - feed.bias).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(GyroBias, RejectsBadConfigurations) {
  GyroBiasEstimator e;
  for (int i = 0; i < 5; ++i) {
    GyroBiasConfig c;
    double* fields[] = {&c.settle_s, &c.min_window_s, &c.max_gyro_radps, &c.max_joint_rate_radps,
                        &c.max_window_rotation_rad};
    *fields[i] = -1.0;
    EXPECT_EQ(e.Configure(c), Status::kInvalidInput) << i;
    *fields[i] = std::numeric_limits<double>::infinity();
    EXPECT_EQ(e.Configure(c), Status::kInvalidInput) << i;
  }
  GyroBiasConfig c;
  c.min_window_s = 0.0;
  EXPECT_EQ(e.Configure(c), Status::kInvalidInput);
}

}  // namespace
}  // namespace fw::estimation
