// identities_test.cc: dynamics identities on both robots (no external oracle needed).
//
// M symmetric positive definite; RNEA = M a + h; J v, Jdot v, Cdot v, Jcom-dot v against central
// finite differences along q(t) = Integrate(q, v, t) (constant v, so d/dt (J v) = Jdot v);
// C v equals the link momenta summed as in thesis Eq. 3.9-3.12; C a + Cdot v equals the
// external wrench about the CoM (Newton-Euler for the whole robot); dM/dt - 2 Cor is skew for
// the Christoffel-consistent Coriolis matrix Cor built from link Jacobians.
#include <cmath>
#include <memory>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "firmware/model/dynamics.h"
#include "tests/firmware/model/test_robots.h"

namespace model_test {
namespace {

constexpr int kSamples = 40;
constexpr double kFdStep = 1e-6;    // s, central differences: truncation ~1e-12, rounding ~1e-10
constexpr double kFdTol = 1e-7;     // relative, for finite-difference comparisons
constexpr double kExactTol = 1e-12; // relative, for identities exact up to rounding

template <class Robot>
class IdentitiesTest : public ::testing::Test {
 protected:
  using Dyn = fw::model::Dynamics<typename Robot::Model>;
  void SetUp() override {
    dyn_ = std::make_unique<Dyn>();
    plus_ = std::make_unique<Dyn>();
    minus_ = std::make_unique<Dyn>();
  }
  // plus_/minus_ at Integrate(q, v, +-kFdStep), same v.
  template <class Q, class V>
  void SetAround(const Q& q, const V& v) {
    Q qp, qm;
    ASSERT_EQ(fw::model::Integrate<typename Robot::Model>(q, v, kFdStep, &qp), fw::Status::kOk);
    ASSERT_EQ(fw::model::Integrate<typename Robot::Model>(q, v, -kFdStep, &qm), fw::Status::kOk);
    ASSERT_EQ(dyn_->Update(q, v), fw::Status::kOk);
    ASSERT_EQ(plus_->Update(qp, v), fw::Status::kOk);
    ASSERT_EQ(minus_->Update(qm, v), fw::Status::kOk);
  }
  std::unique_ptr<Dyn> dyn_, plus_, minus_;
};

using Robots = ::testing::Types<AtlasRobot, H2Robot>;
TYPED_TEST_SUITE(IdentitiesTest, Robots);

TYPED_TEST(IdentitiesTest, MassMatrixIsSymmetricPositiveDefinite) {
  RandomStates<typename TypeParam::Model> rnd(11);
  for (int s = 0; s < kSamples; ++s) {
    ASSERT_EQ(this->dyn_->Update(rnd.Configuration(), rnd.Velocity()), fw::Status::kOk);
    const auto& m = this->dyn_->M();
    EXPECT_EQ((m - m.transpose()).cwiseAbs().maxCoeff(), 0.0);  // filled symmetrically
    Eigen::SelfAdjointEigenSolver<typename TestFixture::Dyn::MassMatrix> eig(m);
    EXPECT_GT(eig.eigenvalues()(0), 0.0);
    Eigen::LLT<typename TestFixture::Dyn::MassMatrix> llt(m);
    EXPECT_EQ(llt.info(), Eigen::Success);
    // The base block carries the total mass.
    EXPECT_NEAR(m(0, 0), TypeParam::Model::kTotalMass_kg, 1e-12 * TypeParam::Model::kTotalMass_kg);
  }
}

TYPED_TEST(IdentitiesTest, InverseDynamicsEqualsMassMatrixTimesAccelerationPlusBias) {
  RandomStates<typename TypeParam::Model> rnd(12);
  typename TestFixture::Dyn::TangentVector tau, ma;
  for (int s = 0; s < kSamples; ++s) {
    const auto q = rnd.Configuration();
    const auto v = rnd.Velocity();
    const auto a = rnd.Acceleration();
    ASSERT_EQ(this->dyn_->Update(q, v), fw::Status::kOk);
    const auto expected = (this->dyn_->M() * a + this->dyn_->h()).eval();
    ASSERT_EQ(this->dyn_->MassMatrixTimes(a, &ma), fw::Status::kOk);
    EXPECT_LT(RelativeError(ma, (this->dyn_->M() * a).eval()), kExactTol);
    ASSERT_EQ(this->dyn_->InverseDynamics(q, v, a, &tau), fw::Status::kOk);
    EXPECT_LT(RelativeError(tau, expected), kExactTol);
  }
}

TYPED_TEST(IdentitiesTest, FrameJacobianAndBiasMatchFiniteDifferences) {
  using Model = typename TypeParam::Model;
  RandomStates<Model> rnd(13);
  typename TestFixture::Dyn::Jacobian jac, jac_p, jac_m;
  for (int s = 0; s < kSamples / 4; ++s) {
    const auto q = rnd.Configuration();
    const auto v = rnd.Velocity();
    this->SetAround(q, v);
    for (int f = 0; f < Model::kNumFrames; ++f) {
      fw::Mat3 r, rp, rm;
      fw::Vec3 p, pp, pm;
      ASSERT_EQ(this->dyn_->FramePlacement(f, &r, &p), fw::Status::kOk);
      ASSERT_EQ(this->plus_->FramePlacement(f, &rp, &pp), fw::Status::kOk);
      ASSERT_EQ(this->minus_->FramePlacement(f, &rm, &pm), fw::Status::kOk);
      // Velocity: linear from the position, angular from dR/dt R^T = [w]x (world axes).
      fw::Vec6 fd_vel;
      fd_vel.head<3>() = (pp - pm) / (2 * kFdStep);
      const fw::Mat3 w_hat = ((rp - rm) / (2 * kFdStep)) * r.transpose();
      fd_vel.tail<3>() << w_hat(2, 1), w_hat(0, 2), w_hat(1, 0);
      ASSERT_EQ(this->dyn_->FrameJacobian(f, &jac), fw::Status::kOk);
      const fw::Vec6 jv = jac * v;
      EXPECT_LT(RelativeError(jv, fd_vel), kFdTol) << Model::kFrames[static_cast<std::size_t>(f)].name;
      fw::Vec6 vel;
      ASSERT_EQ(this->dyn_->FrameVelocity(f, &vel), fw::Status::kOk);
      EXPECT_LT(RelativeError(vel, jv), kExactTol);
      // Bias: d/dt (J v) along the constant-v motion.
      ASSERT_EQ(this->plus_->FrameJacobian(f, &jac_p), fw::Status::kOk);
      ASSERT_EQ(this->minus_->FrameJacobian(f, &jac_m), fw::Status::kOk);
      const fw::Vec6 fd_jdot_v = (jac_p * v - jac_m * v) / (2 * kFdStep);
      fw::Vec6 jdot_v;
      ASSERT_EQ(this->dyn_->FrameJdotV(f, &jdot_v), fw::Status::kOk);
      EXPECT_LT(RelativeError(jdot_v, fd_jdot_v), kFdTol) << Model::kFrames[static_cast<std::size_t>(f)].name;
    }
  }
}

TYPED_TEST(IdentitiesTest, CentroidalAndComBiasMatchFiniteDifferences) {
  RandomStates<typename TypeParam::Model> rnd(14);
  typename TestFixture::Dyn::ComJacobian jcom, jcom_p, jcom_m;
  for (int s = 0; s < kSamples; ++s) {
    const auto q = rnd.Configuration();
    const auto v = rnd.Velocity();
    this->SetAround(q, v);
    const fw::Vec6 fd_cdot_v = (this->plus_->Cmm() * v - this->minus_->Cmm() * v) / (2 * kFdStep);
    EXPECT_LT(RelativeError(this->dyn_->CmmDotV(), fd_cdot_v), kFdTol);
    this->dyn_->CoMJacobian(&jcom);
    this->plus_->CoMJacobian(&jcom_p);
    this->minus_->CoMJacobian(&jcom_m);
    const fw::Vec3 fd_com_vel = (this->plus_->CoM() - this->minus_->CoM()) / (2 * kFdStep);
    EXPECT_LT(RelativeError((jcom * v).eval(), fd_com_vel), kFdTol);
    EXPECT_LT(RelativeError(this->dyn_->CoMVelocity(), (jcom * v).eval()), kExactTol);
    const fw::Vec3 fd_jcom_dot_v = (jcom_p * v - jcom_m * v) / (2 * kFdStep);
    EXPECT_LT(RelativeError(this->dyn_->CoMJdotV(), fd_jcom_dot_v), kFdTol);
    EXPECT_LT(RelativeError(this->dyn_->CentroidalMomentum(), (this->dyn_->Cmm() * v).eval()), kExactTol);
  }
}

// Link momenta summed as in thesis Eq. 3.9-3.12: P = sum m_i v_i, L = sum m_i r_i x v_i + R_i I_i R_i^T w_i.
TYPED_TEST(IdentitiesTest, CentroidalMomentumEqualsSumOfLinkMomenta) {
  using Model = typename TypeParam::Model;
  RandomStates<Model> rnd(15);
  for (int s = 0; s < kSamples; ++s) {
    ASSERT_EQ(this->dyn_->Update(rnd.Configuration(), rnd.Velocity()), fw::Status::kOk);
    const fw::Vec3 com = this->dyn_->CoM();
    fw::Vec6 sum = fw::Vec6::Zero();
    for (int b = 0; b < Model::kNumBodies; ++b) {
      const auto& info = Model::kBodies[static_cast<std::size_t>(b)];
      const fw::Mat3& rot = this->dyn_->BodyRotation(b);
      const fw::Vec3 c = this->dyn_->BodyPosition(b) + rot * fw::Vec3(info.com_m[0], info.com_m[1], info.com_m[2]);
      fw::Vec6 vel;  // body frames come first in kFrames: frame b is body b
      ASSERT_EQ(this->dyn_->FrameVelocity(b, &vel), fw::Status::kOk);
      const fw::Vec3 w = vel.tail<3>();
      const fw::Vec3 vc = vel.head<3>() + w.cross(c - this->dyn_->BodyPosition(b));
      fw::Mat3 ic;
      const double* i = info.inertia;
      ic << i[0], i[1], i[2], i[1], i[3], i[4], i[2], i[4], i[5];
      sum.head<3>() += info.mass_kg * vc;
      sum.tail<3>() += info.mass_kg * (c - com).cross(vc) + rot * ic * rot.transpose() * w;
    }
    EXPECT_LT(RelativeError(this->dyn_->CentroidalMomentum(), sum), kExactTol);
  }
}

// Newton-Euler for the whole robot: the rate of centroidal momentum C a + Cdot v equals the base
// wrench from RNEA (the only external force besides gravity) plus gravity, about the CoM.
TYPED_TEST(IdentitiesTest, CentroidalMomentumRateEqualsExternalWrench) {
  RandomStates<typename TypeParam::Model> rnd(16);
  typename TestFixture::Dyn::TangentVector tau;
  for (int s = 0; s < kSamples; ++s) {
    const auto q = rnd.Configuration();
    const auto v = rnd.Velocity();
    const auto a = rnd.Acceleration();
    ASSERT_EQ(this->dyn_->InverseDynamics(q, v, a, &tau), fw::Status::kOk);
    this->dyn_->ComputeMassMatrix();
    const fw::Mat3& r0 = this->dyn_->BodyRotation(0);
    fw::Vec6 wrench;  // on the base, about the base origin, world axes
    wrench << r0 * tau.template head<3>(), r0 * tau.template segment<3>(3);
    const fw::Vec3 lever = this->dyn_->CoM() - this->dyn_->BodyPosition(0);
    fw::Vec6 expected;
    expected.head<3>() = wrench.head<3>() + TypeParam::Model::kTotalMass_kg * this->dyn_->gravity();
    expected.tail<3>() = wrench.tail<3>() - lever.cross(wrench.head<3>());
    const fw::Vec6 rate = this->dyn_->Cmm() * a + this->dyn_->CmmDotV();
    EXPECT_LT(RelativeError(rate, expected), 1e-11);
  }
}

// Christoffel-consistent Coriolis matrix from link quantities in spatial (world-origin) form:
// Cor = sum_i J_i^T (B_i J_i + I_i Jdot_i), B_i = (1/2)((V_i x*) I_i - I_i (V_i x) + (I_i V_i) xbar*),
// with (f xbar*) V = V x* f (Echeandia & Wensing 2021). Then Mdot - 2 Cor is skew and Cor v = h - g.
TYPED_TEST(IdentitiesTest, MassMatrixDerivativeMinusTwiceCoriolisIsSkew) {
  using Model = typename TypeParam::Model;
  using MatX = Eigen::MatrixXd;
  constexpr int nv = Model::kNv;
  auto cross_motion = [](const fw::Vec6& m) {  // (m x) as a 6x6 matrix, [linear; angular]
    fw::Mat6 x = fw::Mat6::Zero();
    x.block<3, 3>(0, 0) = fw::Skew(m.tail<3>());
    x.block<3, 3>(0, 3) = fw::Skew(m.head<3>());
    x.block<3, 3>(3, 3) = fw::Skew(m.tail<3>());
    return x;
  };
  auto cross_force_bar = [](const fw::Vec6& f) {  // V -> V x* f
    fw::Mat6 x = fw::Mat6::Zero();
    x.block<3, 3>(0, 3) = -fw::Skew(f.head<3>());
    x.block<3, 3>(3, 0) = -fw::Skew(f.head<3>());
    x.block<3, 3>(3, 3) = -fw::Skew(f.tail<3>());
    return x;
  };
  RandomStates<Model> rnd(17);
  typename TestFixture::Dyn::Jacobian jac;
  for (int s = 0; s < kSamples / 4; ++s) {
    const auto q = rnd.Configuration();
    const auto v = rnd.Velocity();
    this->SetAround(q, v);
    auto& dyn = *this->dyn_;
    // Spatial Jacobians (reference point: world origin) and velocities of every body.
    std::vector<MatX> js(Model::kNumBodies);
    std::vector<fw::Vec6> vs(Model::kNumBodies);
    for (int b = 0; b < Model::kNumBodies; ++b) {
      ASSERT_EQ(dyn.FrameJacobian(b, &jac), fw::Status::kOk);
      const fw::Vec3 p = dyn.BodyPosition(b);
      MatX j = jac;
      for (int c = 0; c < nv; ++c) {
        const fw::Vec3 w = jac.col(c).template tail<3>();
        j.block(0, c, 3, 1) = jac.col(c).template head<3>() - w.cross(p);
      }
      js[static_cast<std::size_t>(b)] = j;
      vs[static_cast<std::size_t>(b)] = j * v;
    }
    // The body each velocity coordinate moves: the base for 0..5, body k for 5 + k.
    auto body_of = [](int c) { return c < 6 ? 0 : c - 5; };
    MatX cor = MatX::Zero(nv, nv);
    for (int b = 0; b < Model::kNumBodies; ++b) {
      const auto& info = Model::kBodies[static_cast<std::size_t>(b)];
      const fw::Mat3& rot = dyn.BodyRotation(b);
      const fw::Vec3 c = dyn.BodyPosition(b) + rot * fw::Vec3(info.com_m[0], info.com_m[1], info.com_m[2]);
      fw::Mat3 ic;
      const double* i = info.inertia;
      ic << i[0], i[1], i[2], i[1], i[3], i[4], i[2], i[4], i[5];
      const double m = info.mass_kg;
      fw::Mat6 inertia;
      inertia << m * fw::Mat3::Identity(), -m * fw::Skew(c), m * fw::Skew(c),
          rot * ic * rot.transpose() - m * fw::Skew(c) * fw::Skew(c);
      const MatX& j = js[static_cast<std::size_t>(b)];
      MatX jdot = MatX::Zero(6, nv);
      for (int col = 0; col < nv; ++col) {
        if (j.col(col).isZero(0.0)) continue;
        jdot.col(col) = cross_motion(vs[static_cast<std::size_t>(body_of(col))]) * j.col(col);
      }
      const fw::Vec6 vel = vs[static_cast<std::size_t>(b)];
      const fw::Mat6 bmat = 0.5 * (-cross_motion(vel).transpose() * inertia - inertia * cross_motion(vel) +
                                   cross_force_bar(inertia * vel));
      cor += j.transpose() * (bmat * j + inertia * jdot);
    }
    // Cor v = h(q, v) - g(q).
    auto gravity_only = std::make_unique<typename TestFixture::Dyn>();
    ASSERT_EQ(gravity_only->Update(q, TestFixture::Dyn::TangentVector::Zero()), fw::Status::kOk);
    const Eigen::VectorXd hv = dyn.h() - gravity_only->h();
    EXPECT_LT(RelativeError((cor * v).eval(), hv), 1e-11);
    const MatX mdot = (this->plus_->M() - this->minus_->M()) / (2 * kFdStep);
    const MatX n = mdot - 2.0 * cor;
    EXPECT_LT((n + n.transpose()).cwiseAbs().maxCoeff() / mdot.cwiseAbs().maxCoeff(), kFdTol);
  }
}

}  // namespace
}  // namespace model_test
