// mujoco_oracle_test.cc: our dynamics against MuJoCo 2.2 on both robots, 200 random states each.
//
// Tolerance: 1e-9 relative (max-norm of the difference over max-norm of MuJoCo's value) for M,
// h, RNEA torques, CoM and its Jacobian, every frame's pose, Jacobian and Jdot v, the centroidal
// momentum and the energies. Conventions are mapped explicitly (mujoco_oracle.h).
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "firmware/model/dynamics.h"
#include "tests/firmware/model/mujoco/mujoco_oracle.h"
#include "tests/firmware/model/test_robots.h"

namespace model_test {
namespace {

constexpr int kSamples = 200;
constexpr double kTol = 1e-9;  // relative, max norm

template <class Robot>
class MujocoOracleTest : public ::testing::Test {
 protected:
  using Dyn = fw::model::Dynamics<typename Robot::Model>;

  static void SetUpTestSuite() {
    std::vector<std::string> names;
    using Model = typename Robot::Model;
    for (const auto& j : Model::kJoints) names.push_back(j.name);
    const std::string tmp = std::string("build/") + Model::kRobotName + "_mujoco_test.urdf";
    oracle_ = new MujocoOracle(Robot::kUrdf, Model::kBodies[0].name, tmp, names);
    dyn_ = new Dyn();
  }
  static void TearDownTestSuite() {
    delete oracle_;
    delete dyn_;
  }
  static MujocoOracle* oracle_;
  static Dyn* dyn_;
};
template <class Robot>
MujocoOracle* MujocoOracleTest<Robot>::oracle_ = nullptr;
template <class Robot>
typename MujocoOracleTest<Robot>::Dyn* MujocoOracleTest<Robot>::dyn_ = nullptr;

using Robots = ::testing::Types<AtlasRobot, H2Robot>;
TYPED_TEST_SUITE(MujocoOracleTest, Robots);

TYPED_TEST(MujocoOracleTest, SameSizesMassAndBodies) {
  using Model = typename TypeParam::Model;
  EXPECT_EQ(this->oracle_->nv(), Model::kNv);
  EXPECT_EQ(this->oracle_->model()->nq, Model::kNq);
  EXPECT_NEAR(this->oracle_->Mass(), Model::kTotalMass_kg, 1e-12 * Model::kTotalMass_kg);
  for (const auto& f : Model::kFrames) EXPECT_GE(this->oracle_->Body(f.name), 0) << f.name;
  // MuJoCo's own diagonalisation of the URDF inertias (replaced by the oracle, see its header)
  // is within 1e-8 kg*m^2 of the URDF values (measured: about 2e-9).
  EXPECT_LT(this->oracle_->LoadedInertiaError(), 1e-8);
  std::printf("[ %s ] MuJoCo's loaded inertias differ from the URDF by up to %.2e kg*m^2\n",
              Model::kRobotName, this->oracle_->LoadedInertiaError());
}

TYPED_TEST(MujocoOracleTest, MassMatrixBiasAndInverseDynamicsMatch) {
  using Model = typename TypeParam::Model;
  RandomStates<Model> rnd(1234);
  double worst_m = 0, worst_h = 0, worst_tau = 0;
  for (int s = 0; s < kSamples; ++s) {
    const auto q = rnd.Configuration();
    const auto v = rnd.Velocity();
    const auto a = rnd.Acceleration();
    ASSERT_EQ(this->dyn_->Update(q, v), fw::Status::kOk);
    this->oracle_->Set(q, v);
    const MatX m_ref = this->oracle_->M();
    const VecX h_ref = this->oracle_->h();
    worst_m = std::max(worst_m, RelativeError(MatX(this->dyn_->M()), m_ref));
    worst_h = std::max(worst_h, RelativeError(VecX(this->dyn_->h()), h_ref));
    typename TestFixture::Dyn::TangentVector tau;
    ASSERT_EQ(this->dyn_->InverseDynamics(q, v, a, &tau), fw::Status::kOk);
    worst_tau = std::max(worst_tau, RelativeError(VecX(tau), this->oracle_->InverseDynamics(a)));
  }
  EXPECT_LT(worst_m, kTol);
  EXPECT_LT(worst_h, kTol);
  EXPECT_LT(worst_tau, kTol);
  std::printf("[ %s ] worst relative error over %d states: M %.2e  h %.2e  RNEA %.2e\n",
              Model::kRobotName, kSamples, worst_m, worst_h, worst_tau);
}

TYPED_TEST(MujocoOracleTest, CentreOfMassMomentumAndEnergyMatch) {
  using Model = typename TypeParam::Model;
  RandomStates<Model> rnd(99);
  double worst_com = 0, worst_jcom = 0, worst_mom = 0, worst_ke = 0, worst_pe = 0;
  typename TestFixture::Dyn::ComJacobian jcom;
  for (int s = 0; s < kSamples; ++s) {
    const auto q = rnd.Configuration();
    const auto v = rnd.Velocity();
    ASSERT_EQ(this->dyn_->Update(q, v), fw::Status::kOk);
    this->oracle_->Set(q, v);
    worst_com = std::max(worst_com, RelativeError(this->dyn_->CoM(), this->oracle_->CoM()));
    this->dyn_->CoMJacobian(&jcom);
    worst_jcom = std::max(worst_jcom, RelativeError(MatX(jcom), this->oracle_->CoMJacobian()));
    worst_mom = std::max(worst_mom, RelativeError(this->dyn_->CentroidalMomentum(), this->oracle_->CentroidalMomentum()));
    const double ke = this->oracle_->KineticEnergy(), pe = this->oracle_->PotentialEnergy();
    worst_ke = std::max(worst_ke, std::abs(this->dyn_->KineticEnergy() - ke) / std::abs(ke));
    worst_pe = std::max(worst_pe, std::abs(this->dyn_->PotentialEnergy() - pe) / std::abs(pe));
  }
  EXPECT_LT(worst_com, kTol);
  EXPECT_LT(worst_jcom, kTol);
  EXPECT_LT(worst_mom, kTol);
  EXPECT_LT(worst_ke, kTol);
  EXPECT_LT(worst_pe, kTol);
  std::printf("[ %s ] worst relative error: CoM %.2e  Jcom %.2e  momentum %.2e  KE %.2e  PE %.2e\n",
              Model::kRobotName, worst_com, worst_jcom, worst_mom, worst_ke, worst_pe);
}

TYPED_TEST(MujocoOracleTest, EveryFramePoseJacobianAndBiasMatch) {
  using Model = typename TypeParam::Model;
  RandomStates<Model> rnd(7);
  double worst_pos = 0, worst_rot = 0, worst_jac = 0, worst_jdot = 0;
  typename TestFixture::Dyn::Jacobian jac;
  for (int s = 0; s < kSamples; ++s) {
    const auto q = rnd.Configuration();
    const auto v = rnd.Velocity();
    ASSERT_EQ(this->dyn_->Update(q, v), fw::Status::kOk);
    this->oracle_->Set(q, v);
    for (int f = 0; f < Model::kNumFrames; ++f) {
      const int body = this->oracle_->Body(Model::kFrames[static_cast<std::size_t>(f)].name);
      fw::Mat3 rot;
      fw::Vec3 pos;
      fw::Vec6 jdot_v;
      ASSERT_EQ(this->dyn_->FramePlacement(f, &rot, &pos), fw::Status::kOk);
      ASSERT_EQ(this->dyn_->FrameJacobian(f, &jac), fw::Status::kOk);
      ASSERT_EQ(this->dyn_->FrameJdotV(f, &jdot_v), fw::Status::kOk);
      worst_pos = std::max(worst_pos, RelativeError(pos, this->oracle_->BodyPos(body)));
      worst_rot = std::max(worst_rot, RelativeError(rot, this->oracle_->BodyRot(body)));
      worst_jac = std::max(worst_jac, RelativeError(MatX(jac), this->oracle_->BodyJacobian(body)));
      worst_jdot = std::max(worst_jdot, RelativeError(jdot_v, this->oracle_->BodyJdotV(body)));
    }
  }
  EXPECT_LT(worst_pos, kTol);
  EXPECT_LT(worst_rot, kTol);
  EXPECT_LT(worst_jac, kTol);
  EXPECT_LT(worst_jdot, kTol);
  std::printf("[ %s ] worst relative error over %d frames: pos %.2e  rot %.2e  J %.2e  Jdot*v %.2e\n",
              Model::kRobotName, Model::kNumFrames, worst_pos, worst_rot, worst_jac, worst_jdot);
}

}  // namespace
}  // namespace model_test
