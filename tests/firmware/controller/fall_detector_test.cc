// fall_detector_test.cc: the fall detector on synthetic estimates of the standing robot: quiet
// standing never trips; each check (tilt, low pelvis, support lost while supporting, capture
// point far outside the feet) trips after exactly confirm_ticks ticks, latches, and Reset clears
// it; bad configurations are refused.
#include "firmware/controller/fall_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "firmware/behaviour/standing_posture.h"
#include "firmware/wbc/id_params.h"

namespace fw::controller {
namespace {

class FallDetectorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(wbc::MakeDefaultIdParams(&id_), Status::kOk);
    ASSERT_EQ(detector_.Configure(FallDetectorConfig{}, id_), Status::kOk);
    behaviour::HoldPostureConfig hold;
    ASSERT_EQ(behaviour::MakeStandingHoldConfig(&hold), Status::kOk);
    dyn_ = std::make_unique<RobotDynamics>();
    est_.q = model::NeutralConfiguration<RobotModel>();
    for (int j = 0; j < RobotModel::kNumJoints; ++j) est_.q[7 + j] = hold.q_nominal_rad[static_cast<std::size_t>(j)];
    est_.q[2] = 0.9;
    est_.v.setZero();
    ASSERT_EQ(dyn_->Update(est_.q, est_.v), Status::kOk);
    est_.base_pos_world_m = est_.q.head<3>();
    est_.base_rot_world = Mat3::Identity();
    for (std::size_t f = 0; f < 2; ++f) {
      ASSERT_EQ(dyn_->FramePlacement(id_.contacts[f].frame, &est_.sole_rot_world[f], &est_.sole_pos_world_m[f]),
                Status::kOk);
    }
    est_.contact = estimation::ContactState::kDouble;
    est_.com_offset.com_vel_fk_world_mps.setZero();
  }
  // Runs n ticks; the tick (1-based) at which a reason first appeared, or 0.
  int RunUntilDetected(int n, bool support_planned = true) {
    for (int k = 1; k <= n; ++k) {
      if (detector_.Update(est_, *dyn_, support_planned) != FallReason::kNone) return k;
    }
    return 0;
  }

  wbc::IdParams id_;
  FallDetector detector_;
  std::unique_ptr<RobotDynamics> dyn_;
  estimation::EstimatorOutput est_;
};

TEST_F(FallDetectorTest, QuietStandingNeverTrips) {
  EXPECT_EQ(RunUntilDetected(2000), 0);
  EXPECT_LT(detector_.tilt_rad(), 1e-12);
  EXPECT_GT(detector_.reference_height_m(), 0.6) << "pelvis over the soles";
  EXPECT_EQ(detector_.capture_outside_m(), 0.0);
}

TEST_F(FallDetectorTest, TiltTripsAfterTheConfirmTicksAndLatches) {
  ASSERT_EQ(RunUntilDetected(10), 0);
  est_.base_rot_world = Eigen::AngleAxisd(0.75, Vec3::UnitY()).toRotationMatrix();
  EXPECT_EQ(RunUntilDetected(100), FallDetectorConfig{}.confirm_ticks);
  EXPECT_EQ(detector_.reason(), FallReason::kTilt);
  est_.base_rot_world = Mat3::Identity();  // upright again: still latched
  EXPECT_EQ(detector_.Update(est_, *dyn_, true), FallReason::kTilt);
  detector_.Reset();
  EXPECT_EQ(RunUntilDetected(100), 0);
  // 0.6 rad (34 degrees) is a lean, not a fall.
  est_.base_rot_world = Eigen::AngleAxisd(0.6, Vec3::UnitX()).toRotationMatrix();
  EXPECT_EQ(RunUntilDetected(1000), 0);
}

TEST_F(FallDetectorTest, ATickOfNoiseDoesNotTrip) {
  ASSERT_EQ(RunUntilDetected(10), 0);
  for (int k = 0; k < 100; ++k) {
    est_.base_rot_world = k % 4 == 0 ? Mat3(Eigen::AngleAxisd(1.0, Vec3::UnitY())) : Mat3::Identity();
    ASSERT_EQ(detector_.Update(est_, *dyn_, true), FallReason::kNone) << k;
  }
}

TEST_F(FallDetectorTest, LowPelvisTrips) {
  ASSERT_EQ(RunUntilDetected(10), 0);
  const double h = detector_.reference_height_m();
  est_.base_pos_world_m.z() -= 0.2 * h;  // a deep squat: fine
  EXPECT_EQ(RunUntilDetected(500), 0);
  est_.base_pos_world_m.z() -= 0.3 * h;  // half the standing height
  EXPECT_EQ(RunUntilDetected(100), FallDetectorConfig{}.confirm_ticks);
  EXPECT_EQ(detector_.reason(), FallReason::kLowPelvis);
}

TEST_F(FallDetectorTest, SupportLostTripsOnlyWhenTheBehaviourPlansSupport) {
  est_.contact = estimation::ContactState::kNone;
  EXPECT_EQ(RunUntilDetected(1000, false), 0) << "a planned flight phase is not a fall";
  detector_.Reset();
  const FallDetectorConfig c;
  EXPECT_EQ(RunUntilDetected(1000, true), c.max_unsupported_ticks + c.confirm_ticks);
  EXPECT_EQ(detector_.reason(), FallReason::kSupportLost);
}

TEST_F(FallDetectorTest, CapturePointFarOutsideTheFeetTrips) {
  ASSERT_EQ(RunUntilDetected(10), 0);
  // 0.5 m/s: the capture point moves about 0.15 m: a step would catch it.
  est_.com_offset.com_vel_fk_world_mps = Vec3(0.5, 0.0, 0.0);
  EXPECT_EQ(RunUntilDetected(200), 0);
  EXPECT_GT(detector_.capture_outside_m(), 0.0);
  // 2.5 m/s sideways: about 0.7 m out.
  est_.com_offset.com_vel_fk_world_mps = Vec3(0.0, 2.5, 0.0);
  EXPECT_EQ(RunUntilDetected(100), FallDetectorConfig{}.confirm_ticks);
  EXPECT_EQ(detector_.reason(), FallReason::kCapturePoint);
  EXPECT_GT(detector_.capture_outside_m(), FallDetectorConfig{}.max_capture_outside_m);
}

TEST_F(FallDetectorTest, NonFiniteEstimatesTrip) {
  est_.base_rot_world(2, 2) = std::nan("");
  EXPECT_EQ(RunUntilDetected(100), FallDetectorConfig{}.confirm_ticks);
}

TEST(FallDetector, RefusesBadConfigurations) {
  wbc::IdParams id;
  ASSERT_EQ(wbc::MakeDefaultIdParams(&id), Status::kOk);
  FallDetector d;
  FallDetectorConfig c;
  c.max_tilt_rad = std::nan("");
  EXPECT_EQ(d.Configure(c, id), Status::kInvalidInput);
  c = FallDetectorConfig{};
  c.min_height_ratio = 1.2;
  EXPECT_EQ(d.Configure(c, id), Status::kInvalidInput);
  c = FallDetectorConfig{};
  c.confirm_ticks = 0;
  EXPECT_EQ(d.Configure(c, id), Status::kInvalidInput);
  c = FallDetectorConfig{};
  c.max_capture_outside_m = -1.0;
  EXPECT_EQ(d.Configure(c, id), Status::kInvalidInput);
}

}  // namespace
}  // namespace fw::controller
