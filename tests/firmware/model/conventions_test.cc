// conventions_test.cc: the conventions written in the generated header hold, checked by behaviour.
#include <cmath>
#include <memory>
#include <string_view>

#include <gtest/gtest.h>

#include "firmware/model/dynamics.h"
#include "firmware/model/robot.h"
#include "tests/firmware/model/test_robots.h"

namespace model_test {
namespace {

using Atlas = AtlasRobot::Model;
using AtlasDyn = fw::model::Dynamics<Atlas>;

TEST(ModelConventions, HeaderDeclaresWhatTheDynamicsDo) {
  EXPECT_EQ(std::string_view(Atlas::kQuatOrder), "wxyz");
  EXPECT_EQ(std::string_view(Atlas::kBaseLinearVelocityFrame), "base");
  EXPECT_EQ(std::string_view(Atlas::kBaseAngularVelocityFrame), "base");
  EXPECT_EQ(std::string_view(Atlas::kBaseVelocityOrder), "linear_first");
}

// q[3..6] = (cos(t/2), 0, 0, sin(t/2)) is a rotation by t about world z: w comes first.
TEST(ModelConventions, QuaternionIsWxyz) {
  auto dyn = std::make_unique<AtlasDyn>();
  auto q = fw::model::NeutralConfiguration<Atlas>();
  const double t = 0.7;
  q(3) = std::cos(t / 2);
  q(6) = std::sin(t / 2);
  ASSERT_EQ(dyn->ComputeKinematics(q), fw::Status::kOk);
  const fw::Mat3 expected = Eigen::AngleAxisd(t, fw::Vec3::UnitZ()).toRotationMatrix();
  EXPECT_LT((dyn->BodyRotation(0) - expected).cwiseAbs().maxCoeff(), 1e-15);
}

// With the base yawed by 90 degrees, v = e0 (base-frame x) moves the base along world +y, and
// v = e3 (base-frame roll rate) rotates it about its own x axis (world +y): both base-frame.
TEST(ModelConventions, BaseVelocityIsLinearFirstInBaseFrame) {
  auto dyn = std::make_unique<AtlasDyn>();
  auto q = fw::model::NeutralConfiguration<Atlas>();
  q(3) = std::cos(M_PI / 4);
  q(6) = std::sin(M_PI / 4);
  ASSERT_EQ(dyn->ComputeKinematics(q), fw::Status::kOk);
  AtlasDyn::Jacobian jac;
  ASSERT_EQ(dyn->FrameJacobian(0, &jac), fw::Status::kOk);  // frame 0 is the base link
  EXPECT_LT((jac.col(0) - (fw::Vec6() << 0, 1, 0, 0, 0, 0).finished()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((jac.col(3) - (fw::Vec6() << 0, 0, 0, 0, 1, 0).finished()).cwiseAbs().maxCoeff(), 1e-15);
  // Integrate moves along the same directions.
  AtlasDyn::TangentVector v = AtlasDyn::TangentVector::Zero();
  v(0) = 1.0;
  fw::Vec<Atlas::kNq> q1;
  ASSERT_EQ(fw::model::Integrate<Atlas>(q, v, 0.1, &q1), fw::Status::kOk);
  EXPECT_LT((q1.head<3>() - fw::Vec3(0, 0.1, 0)).norm(), 1e-15);
}

// Facts of the project's robot from the drcsim data (shared/data/README.md): 30 joints in
// AtlasState order, 174.308 kg, CoM at q = 0 (0.0004, 0.0011, 0.2888) m in the pelvis frame,
// soles 0.936 m below the pelvis, two soles with four corners each, two palms.
TEST(ProjectRobot, MatchesTheDrcsimFigures) {
  EXPECT_EQ(Atlas::kNumJoints, 30);
  EXPECT_EQ(Atlas::kNv, 36);
  EXPECT_EQ(std::string_view(Atlas::kJoints[0].name), "back_bkz");
  EXPECT_EQ(std::string_view(Atlas::kJoints[3].name), "neck_ry");
  EXPECT_EQ(std::string_view(Atlas::kJoints[29].name), "r_arm_wry2");
  EXPECT_NEAR(Atlas::kTotalMass_kg, 174.308, 5e-4);
  auto dyn = std::make_unique<AtlasDyn>();
  EXPECT_LT((dyn->CoM() - fw::Vec3(0.0004, 0.0011, 0.2888)).cwiseAbs().maxCoeff(), 5e-5);
  ASSERT_EQ(Atlas::kNumSoles, 2);
  for (const auto& sole : Atlas::kSoles) {
    fw::Mat3 r;
    fw::Vec3 p;
    ASSERT_EQ(dyn->FramePlacement(sole.frame, &r, &p), fw::Status::kOk);
    EXPECT_NEAR(p.z(), -0.9361, 1e-4);
    EXPECT_EQ(sole.num_contacts, 4);
    for (int c = 0; c < sole.num_contacts; ++c) {
      fw::Vec3 pc;
      ASSERT_EQ(dyn->FramePlacement(Atlas::kContactFrames[static_cast<std::size_t>(sole.first_contact + c)], &r, &pc),
                fw::Status::kOk);
      EXPECT_NEAR(pc.z(), p.z(), 1e-12);  // corners lie in the sole plane
    }
  }
  EXPECT_EQ(Atlas::kNumHands, 2);
  EXPECT_EQ(fw::model::FindFrame<Atlas>("l_palm"), Atlas::kHandFrames[0]);
  EXPECT_EQ(fw::model::FindJoint<Atlas>("l_leg_kny"), 7);
  EXPECT_EQ(fw::model::FindFrame<Atlas>("no_such_frame"), -1);
}

// The firmware's own instance (fw::RobotDynamics, for whatever ROBOT= selects) works.
TEST(ProjectRobot, BuildRobotDynamicsIsUsable) {
  static fw::RobotDynamics dyn;
  EXPECT_EQ(dyn.Update(fw::model::NeutralConfiguration<fw::RobotModel>(), fw::RobotDynamics::TangentVector::Zero()),
            fw::Status::kOk);
  EXPECT_GT(dyn.M().diagonal().minCoeff(), 0.0);
  EXPECT_NEAR(dyn.M()(0, 0), fw::RobotModel::kTotalMass_kg, 1e-9);
}

TEST(ModelInputs, NonFiniteOrBadQuaternionGivesStatusAndNeutralState) {
  auto dyn = std::make_unique<AtlasDyn>();
  auto neutral = std::make_unique<AtlasDyn>();
  RandomStates<Atlas> rnd(3);
  auto q = rnd.Configuration();
  q(9) = std::nan("");
  EXPECT_EQ(dyn->Update(q, rnd.Velocity()), fw::Status::kInvalidInput);
  EXPECT_EQ(dyn->M(), neutral->M());
  EXPECT_EQ(dyn->h(), neutral->h());
  q = rnd.Configuration();
  q.segment<4>(3) *= 2.0;  // |quaternion| = 2
  EXPECT_EQ(dyn->ComputeKinematics(q), fw::Status::kInvalidInput);
  EXPECT_EQ(dyn->CoM(), neutral->CoM());
  q.segment<4>(3) *= 0.5 * (1.0 + 1e-4);  // slightly off unit: accepted and normalised
  EXPECT_EQ(dyn->ComputeKinematics(q), fw::Status::kOk);
  auto v = rnd.Velocity();
  v(4) = std::numeric_limits<double>::infinity();
  ASSERT_EQ(dyn->ComputeKinematics(fw::model::NeutralConfiguration<Atlas>()), fw::Status::kOk);
  EXPECT_EQ(dyn->ComputeVelocityTerms(v), fw::Status::kInvalidInput);
  EXPECT_EQ(dyn->h(), neutral->h());  // the terms of v = 0 (gravity only)
  AtlasDyn::TangentVector tau;
  EXPECT_EQ(dyn->InverseDynamics(rnd.Configuration(), v, rnd.Acceleration(), &tau), fw::Status::kInvalidInput);
  EXPECT_TRUE(tau.isZero(0.0));
  AtlasDyn::Jacobian jac;
  fw::Vec6 jdot_v;
  EXPECT_EQ(dyn->FrameJacobian(Atlas::kNumFrames, &jac), fw::Status::kOutOfRange);
  EXPECT_TRUE(jac.isZero(0.0));
  EXPECT_EQ(dyn->FrameJdotV(-1, &jdot_v), fw::Status::kOutOfRange);
  fw::Vec<Atlas::kNq> q1;
  EXPECT_EQ(fw::model::Integrate<Atlas>(q, v, 0.01, &q1), fw::Status::kInvalidInput);
}

}  // namespace
}  // namespace model_test
