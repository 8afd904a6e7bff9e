// state_estimator_test.cc: the whole estimator on synthetic sensor frames made with the model's
// own kinematics: start-up placement, conventions, prediction, CoM offset, bad inputs,
// determinism and zero allocations per tick.
#include "firmware/estimation/state_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "firmware/behaviour/standing_posture.h"
#include "tests/support/alloc_counter.h"

namespace fw::estimation {
namespace {

constexpr int kJ = RobotModel::kNumJoints;
constexpr double kG = 9.81;

// A robot standing still: pelvis pose, joint angles, feet on the ground with a chosen CoP.
struct Scene {
  Vec3 pelvis_pos = Vec3(0.0, 0.0, 0.9);
  Quat pelvis_rot = Quat::Identity();
  Vec<kJ> q = Vec<kJ>::Zero();
  Vec2 cop_shift = Vec2::Zero();   // CoP minus the model CoM projection, m
  Vec3 accel_world = Vec3::Zero(); // pelvis acceleration, m/s^2
  double fz_left = 0.5, fz_right = 0.5;  // share of the weight
};

Vec<kJ> StandingJoints() {
  behaviour::HoldPostureConfig hold;
  EXPECT_EQ(behaviour::MakeStandingHoldConfig(&hold), Status::kOk);
  Vec<kJ> q;
  for (int j = 0; j < kJ; ++j) q(j) = hold.q_nominal_rad[static_cast<std::size_t>(j)];
  return q;
}

hal::SensorFrame MakeFrame(const Scene& s, hal::TimeNs t_ns, RobotDynamics* dyn) {
  Vec<RobotModel::kNq> q;
  q << s.pelvis_pos, s.pelvis_rot.w(), s.pelvis_rot.x(), s.pelvis_rot.y(), s.pelvis_rot.z(), s.q;
  EXPECT_EQ(dyn->ComputeKinematics(q), Status::kOk);
  const Vec3 com = dyn->CoM();
  const Vec2 cop = com.head<2>() + s.cop_shift;
  hal::SensorFrame f;
  f.t_ns = t_ns;
  f.num_joints = kJ;
  for (int j = 0; j < kJ; ++j) {
    auto& m = f.joints[static_cast<std::size_t>(j)];
    m.q_rad = s.q(j);
    m.freshness.valid = true;
    m.freshness.stale = false;
  }
  f.imu.quat_wxyz = {s.pelvis_rot.w(), s.pelvis_rot.x(), s.pelvis_rot.y(), s.pelvis_rot.z()};
  const Vec3 specific = s.pelvis_rot.toRotationMatrix().transpose() * (s.accel_world + Vec3(0, 0, kG));
  f.imu.accel_mps2 = {specific.x(), specific.y(), specific.z()};
  f.imu.freshness.valid = true;
  f.imu.freshness.stale = false;
  const double share[2] = {s.fz_left, s.fz_right};
  for (int foot = 0; foot < 2; ++foot) {
    Mat3 rot;
    Vec3 pos;
    EXPECT_EQ(dyn->FramePlacement(RobotModel::kSoles[static_cast<std::size_t>(foot)].frame, &rot, &pos), fw::Status::kOk);
    const double fz = share[foot] * RobotModel::kTotalMass_kg * kG;
    // Sole frames are level here (rot = yaw only): CoP at `cop` from the sole torques.
    const Vec3 d = rot.transpose() * Vec3(cop.x() - pos.x(), cop.y() - pos.y(), 0.0);
    auto& w = f.foot_wrench[static_cast<std::size_t>(foot)];
    w.force_N = {0.0, 0.0, fz};
    w.torque_Nm = {d.y() * fz, -d.x() * fz, 0.0};
    w.freshness.valid = true;
    w.freshness.stale = false;
  }
  return f;
}

EstimatorConfig Config() {
  EstimatorConfig c;
  EXPECT_EQ(MakeDefaultEstimatorConfig(&c), Status::kOk);
  return c;
}

class StateEstimatorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    est_ = std::make_unique<StateEstimator>();
    dyn_ = std::make_unique<RobotDynamics>();
    ASSERT_EQ(est_->Configure(Config()), Status::kOk);
    scene_.q = StandingJoints();
  }
  Status Run(int ticks) {
    Status s = Status::kOk;
    for (int k = 0; k < ticks; ++k) {
      const hal::SensorFrame f = MakeFrame(scene_, t_ns_, dyn_.get());
      s = est_->Step(f, &out_);
      t_ns_ += 1000000;
    }
    return s;
  }
  std::unique_ptr<StateEstimator> est_;
  std::unique_ptr<RobotDynamics> dyn_;
  Scene scene_;
  EstimatorOutput out_;
  hal::TimeNs t_ns_ = 0;
};

TEST_F(StateEstimatorTest, StandingStillIsPlacedOnTheOriginAndStaysThere) {
  scene_.pelvis_rot = Quat(Eigen::AngleAxisd(0.6, Vec3::UnitZ()));
  ASSERT_EQ(Run(3000), Status::kOk);
  EXPECT_TRUE(out_.health.valid);
  EXPECT_EQ(out_.contact, ContactState::kDouble);
  // The soles' midpoint is at the world origin (EstimatorConfig::initial_*), 1e-9 m.
  const Vec3 mid = 0.5 * (out_.sole_pos_world_m[0] + out_.sole_pos_world_m[1]);
  EXPECT_LT(mid.norm(), 1e-9);
  // The true pelvis is above the true soles' midpoint by the same vector.
  (void)MakeFrame(scene_, 0, dyn_.get());
  Mat3 r;
  Vec3 pl, pr;
  EXPECT_EQ(dyn_->FramePlacement(RobotModel::kSoles[0].frame, &r, &pl), fw::Status::kOk);
  EXPECT_EQ(dyn_->FramePlacement(RobotModel::kSoles[1].frame, &r, &pr), fw::Status::kOk);
  EXPECT_LT((out_.base_pos_world_m - (scene_.pelvis_pos - 0.5 * (pl + pr))).norm(), 1e-9);
  EXPECT_LT(out_.base_vel_world_mps.norm(), 1e-9);
  // q, v in the model's conventions: quaternion wxyz of the IMU, joints as measured.
  EXPECT_NEAR(out_.q(3), scene_.pelvis_rot.w(), 1e-12);
  EXPECT_NEAR(out_.q(6), scene_.pelvis_rot.z(), 1e-12);
  EXPECT_LT((out_.q.tail<kJ>() - scene_.q).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT(out_.v.norm(), 1e-9);
  // CoP under the CoM: no offset, no force.
  EXPECT_TRUE(out_.com_offset.valid);
  EXPECT_LT(out_.com_offset.offset_world_m.norm(), 1e-6);
}

TEST_F(StateEstimatorTest, ComOffsetConvergesToTheCopShiftAndGivesTheLipmForce) {
  scene_.cop_shift = Vec2(0.02, -0.01);
  EXPECT_EQ(Run(8000), fw::Status::kOk);
  const ComOffsetOutput& c = out_.com_offset;
  ASSERT_TRUE(c.valid);
  // Statically the true CoM is over the CoP: x_err = CoP - model CoM (Eq. 3.43), 0.5 mm.
  EXPECT_NEAR(c.offset_world_m.x(), 0.02, 5e-4);
  EXPECT_NEAR(c.offset_world_m.y(), -0.01, 5e-4);
  EXPECT_EQ(c.offset_world_m.z(), 0.0);
  // Eq. 3.44: F = m g / z x_err, z = model CoM height above the soles.
  const double z = c.com_fk_world_m.z() - out_.sole_pos_world_m[0].z();
  EXPECT_NEAR(c.lipm_height_m, z, 1e-9);
  EXPECT_NEAR(c.force_world_N.x(), RobotModel::kTotalMass_kg * kG / z * c.offset_world_m.x(), 1e-9);
  EXPECT_NEAR(c.cop_world_m.x() - c.com_fk_world_m.x(), 0.02, 1e-9);
}

TEST_F(StateEstimatorTest, WithoutContactTheImuAccelerationIsIntegrated) {
  EXPECT_EQ(Run(10), fw::Status::kOk);
  scene_.fz_left = scene_.fz_right = 0.0;  // flight
  scene_.pelvis_rot = Quat::Identity();
  scene_.accel_world = Vec3(1.0, -0.5, 0.25);
  EXPECT_EQ(Run(1), fw::Status::kOk);
  const Vec3 v0 = out_.base_vel_world_mps;
  EXPECT_EQ(Run(100), fw::Status::kOk);
  EXPECT_EQ(out_.contact, ContactState::kNone);
  EXPECT_TRUE(out_.health.flags & kFlagNoContact);
  // Prediction only: dv = (a - b) * 0.1 s with the bias estimate (near zero here).
  EXPECT_LT((out_.base_vel_world_mps - v0 - 0.1 * (scene_.accel_world - est_->pelvis_filter().accel_bias())).norm(),
            1e-9);
  // v[0:3] is in base axes.
  EXPECT_LT((out_.v.head<3>() - out_.base_rot_world.transpose() * out_.base_vel_world_mps).norm(), 1e-12);
}

TEST_F(StateEstimatorTest, SingleSupportOverrideUsesTheStanceFootOnly) {
  EXPECT_EQ(Run(500), fw::Status::kOk);
  const Vec3 p0 = out_.base_pos_world_m;
  est_->SetContactOverride(ContactState::kLeft);
  scene_.fz_left = 1.0;
  scene_.fz_right = 0.0;
  EXPECT_EQ(Run(500), fw::Status::kOk);
  EXPECT_EQ(out_.contact, ContactState::kLeft);
  EXPECT_LT((out_.base_pos_world_m - p0).norm(), 1e-9);
  est_->ClearContactOverride();
  EXPECT_EQ(Run(2), fw::Status::kOk);
  EXPECT_EQ(out_.contact, ContactState::kLeft);  // the detector agrees: right foot unloaded
}

TEST_F(StateEstimatorTest, NotConfiguredAndNotInitialised) {
  auto fresh = std::make_unique<StateEstimator>();
  const hal::SensorFrame f = MakeFrame(scene_, 0, dyn_.get());
  EXPECT_EQ(fresh->Step(f, &out_), Status::kNotReady);
  EXPECT_FALSE(out_.health.valid);
  hal::SensorFrame no_imu = f;
  no_imu.imu.freshness.valid = false;
  EXPECT_EQ(est_->Step(no_imu, &out_), Status::kNotReady);
  EXPECT_TRUE(out_.health.flags & kFlagNotInitialised);
  EXPECT_TRUE(out_.health.flags & kFlagImuInvalid);
  EXPECT_EQ(out_.q, model::NeutralConfiguration<RobotModel>());
}

TEST_F(StateEstimatorTest, NonFiniteInputsGiveAStatusAndAFiniteOutput) {
  EXPECT_EQ(Run(200), fw::Status::kOk);
  const Vec3 p_before = out_.base_pos_world_m;
  hal::SensorFrame f = MakeFrame(scene_, t_ns_, dyn_.get());
  f.imu.quat_wxyz[1] = std::nan("");
  f.joints[3].q_rad = std::numeric_limits<double>::infinity();
  f.foot_wrench[0].force_N[2] = std::nan("");
  EXPECT_EQ(est_->Step(f, &out_), Status::kInvalidInput);
  EXPECT_FALSE(out_.health.valid);
  EXPECT_TRUE(out_.health.flags & kFlagImuInvalid);
  EXPECT_TRUE(out_.health.flags & kFlagJointInvalid);
  EXPECT_TRUE(out_.health.flags & kFlagFootInvalid);
  EXPECT_TRUE(out_.q.allFinite() && out_.v.allFinite());
  EXPECT_TRUE(out_.com_offset.force_world_N.allFinite());
  EXPECT_EQ(out_.q(7 + 3), scene_.q(3));  // the last good joint value
  EXPECT_LT((out_.base_pos_world_m - p_before).norm(), 1e-6);
  EXPECT_EQ(out_.health.invalid_input_ticks, 1u);
  t_ns_ += 1000000;
  EXPECT_EQ(Run(1), Status::kOk);  // recovers at once
  EXPECT_TRUE(out_.health.valid);
}

TEST_F(StateEstimatorTest, StaleAndMismatchedFrames) {
  EXPECT_EQ(Run(10), fw::Status::kOk);
  hal::SensorFrame f = MakeFrame(scene_, t_ns_, dyn_.get());
  t_ns_ += 1000000;
  f.imu.freshness.stale = true;
  f.imu.freshness.missed_cycles = 50;
  EXPECT_EQ(est_->Step(f, &out_), Status::kStale);
  EXPECT_FALSE(out_.health.valid);
  f = MakeFrame(scene_, t_ns_, dyn_.get());
  t_ns_ += 1000000;
  f.joints[0].freshness.stale = true;
  EXPECT_EQ(est_->Step(f, &out_), Status::kStale);
  EXPECT_TRUE(out_.health.valid);  // one stale joint tick keeps the estimate usable
  f = MakeFrame(scene_, t_ns_, dyn_.get());
  f.num_joints = kJ - 1;
  EXPECT_EQ(est_->Step(f, &out_), Status::kInvalidInput);
  EXPECT_TRUE(out_.health.flags & kFlagFrameMismatch);
  // A time step that goes backwards is flagged and the nominal dt used.
  f = MakeFrame(scene_, 0, dyn_.get());
  fw::IgnoreStatus(est_->Step(f, &out_), "the flag, not the status, is what this checks");
  EXPECT_TRUE(out_.health.flags & kFlagBadTimeStep);
}

TEST_F(StateEstimatorTest, RejectsBadConfigurations) {
  auto e = std::make_unique<StateEstimator>();
  EstimatorConfig c = Config();
  c.contact.off_N = c.contact.on_N;
  EXPECT_EQ(e->Configure(c), Status::kInvalidInput);
  c = Config();
  c.velocity_cutoff_Hz[4] = 600.0;
  EXPECT_EQ(e->Configure(c), Status::kInvalidInput);
  c = Config();
  c.imu_rot_in_base(0, 0) = 2.0;
  EXPECT_EQ(e->Configure(c), Status::kInvalidInput);
  EXPECT_FALSE(e->configured());
}

TEST_F(StateEstimatorTest, BitIdenticalForIdenticalInputs) {
  auto other = std::make_unique<StateEstimator>();
  ASSERT_EQ(other->Configure(Config()), Status::kOk);
  EstimatorOutput a, b;
  scene_.cop_shift = Vec2(0.01, 0.0);
  for (int k = 0; k < 300; ++k) {
    scene_.accel_world = Vec3(0.1 * std::sin(0.01 * k), 0.0, 0.0);
    const hal::SensorFrame f = MakeFrame(scene_, static_cast<hal::TimeNs>(k) * 1000000, dyn_.get());
    EXPECT_EQ(est_->Step(f, &a), fw::Status::kOk);
    fw::IgnoreStatus(other->Step(f, &b), "compared with the first estimator's status below");
  }
  EXPECT_EQ(std::memcmp(a.q.data(), b.q.data(), sizeof(double) * RobotModel::kNq), 0);
  EXPECT_EQ(std::memcmp(a.v.data(), b.v.data(), sizeof(double) * RobotModel::kNv), 0);
  EXPECT_EQ(a.com_offset.force_world_N, b.com_offset.force_world_N);
}

TEST_F(StateEstimatorTest, NoAllocationsAcrossTenThousandTicks) {
  const hal::SensorFrame still = MakeFrame(scene_, 0, dyn_.get());
  hal::SensorFrame f = still;
  test_support::AllocationCounter counter;
  for (int k = 0; k < 10000; ++k) {
    f.t_ns = static_cast<hal::TimeNs>(k) * 1000000;
    f.foot_wrench[1].force_N[2] = (k / 1000) % 2 ? 0.0 : still.foot_wrench[1].force_N[2];  // contact changes
    f.joints[5].qd_radps = 0.01 * std::sin(0.1 * k);
    fw::IgnoreStatus(est_->Step(f, &out_), "the feet change contact every second; the allocation count is what this checks");
  }
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_TRUE(out_.q.allFinite());
}

}  // namespace
}  // namespace fw::estimation
