// energy_test.cc: free-floating motion without gravity conserves energy and centroidal momentum.
//
// The robot starts with random joint and base velocities and no torques; the state
// (p, quaternion, joints, v) is integrated with classical RK4 (dt 1 ms, 0.5 s) as a plain ODE:
// pdot = R v_lin, quat-dot = quat (0, w) / 2, qdot = v_joints, vdot = -M^-1 h. A wrong h or M
// breaks conservation long before RK4's own error (~1e-12 here) shows.
#include <memory>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "firmware/model/dynamics.h"
#include "tests/firmware/model/test_robots.h"

namespace model_test {
namespace {

template <class Robot>
class EnergyTest : public ::testing::Test {};
using Robots = ::testing::Types<AtlasRobot, H2Robot>;
TYPED_TEST_SUITE(EnergyTest, Robots);

TYPED_TEST(EnergyTest, FreeFloatingMotionConservesEnergyAndMomentum) {
  using Model = typename TypeParam::Model;
  using Dyn = fw::model::Dynamics<Model>;
  constexpr int nq = Model::kNq, nv = Model::kNv;
  using State = fw::Vec<nq + nv>;
  auto dyn = std::make_unique<Dyn>();
  dyn->SetGravity(fw::Vec3::Zero());
  auto deriv = [&](const State& x) {
    typename Dyn::ConfigVector q = x.template head<nq>();
    q.template segment<4>(3).normalize();
    const typename Dyn::TangentVector v = x.template tail<nv>();
    EXPECT_EQ(dyn->Update(q, v), fw::Status::kOk);
    State dx;
    const fw::Quat quat = fw::model::BaseQuaternion(q);
    dx.template head<3>() = quat.toRotationMatrix() * v.template head<3>();
    const fw::Quat wq(0.0, v(3), v(4), v(5));
    const fw::Quat qdot = quat * wq;
    dx.template segment<4>(3) << 0.5 * qdot.w(), 0.5 * qdot.x(), 0.5 * qdot.y(), 0.5 * qdot.z();
    dx.template segment<Model::kNumJoints>(7) = v.template tail<Model::kNumJoints>();
    dx.template tail<nv>() = dyn->M().llt().solve(-dyn->h());
    return dx;
  };
  RandomStates<Model> rnd(21);
  State x;
  x.template head<nq>() = rnd.Configuration();
  x.template tail<nv>() = rnd.Vector(1.0);
  ASSERT_EQ(dyn->Update(x.template head<nq>(), x.template tail<nv>()), fw::Status::kOk);
  const double e0 = dyn->KineticEnergy() + dyn->PotentialEnergy();
  const fw::Vec6 h0 = dyn->CentroidalMomentum();
  const double dt = 1e-3;
  double worst_e = 0.0, worst_h = 0.0;
  for (int step = 0; step < 500; ++step) {
    const State k1 = deriv(x);
    const State k2 = deriv(x + 0.5 * dt * k1);
    const State k3 = deriv(x + 0.5 * dt * k2);
    const State k4 = deriv(x + dt * k3);
    x += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    x.template segment<4>(3).normalize();
    ASSERT_EQ(dyn->Update(x.template head<nq>(), x.template tail<nv>()), fw::Status::kOk);
    worst_e = std::max(worst_e, std::abs(dyn->KineticEnergy() + dyn->PotentialEnergy() - e0) / e0);
    worst_h = std::max(worst_h, (dyn->CentroidalMomentum() - h0).cwiseAbs().maxCoeff() / h0.cwiseAbs().maxCoeff());
  }
  EXPECT_GT(e0, 1.0);  // J: the motion is not trivial
  EXPECT_LT(worst_e, 1e-8);
  EXPECT_LT(worst_h, 1e-8);
  std::printf("[ %s ] 0.5 s free flight: energy %.3f J, worst relative drift %.2e, momentum drift %.2e\n",
              Model::kRobotName, e0, worst_e, worst_h);
}

}  // namespace
}  // namespace model_test
