// id_qp_test.cc: the whole inverse dynamics QP with the default weights: physics of the solution
// against the RNEA (an independent path through the model), every inequality satisfied,
// force compensation (Eq. 3.45), structural-change smoothing (3.5.1), failure fallback,
// parameter checks and zero allocations.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/wbc/inverse_dynamics.h"
#include "tests/firmware/wbc/wbc_test_support.h"
#include "tests/support/alloc_counter.h"

namespace fw::wbc {
namespace {

constexpr double kMg = RobotModel::kTotalMass_kg * 9.81;

class IdQpTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(MakeDefaultIdParams(&params_), Status::kOk);
    test::StandingState(&q_, &v_);
    ASSERT_EQ(dyn_.Update(q_, v_), Status::kOk);
    targets_ = test::HoldTargets(dyn_, params_, q_);
    ASSERT_EQ(id_.Configure(params_), Status::kOk);
  }

  // Every inequality of the last QP holds at its solution (N, N m), and the wrenches satisfy
  // Eq. 3.30-3.32 directly in the sole frames.
  void ExpectConstraintsHold(const IdOutput& out, double tol = 1e-6) {
    const IdProblem& p = id_.problem();
    const VariableVec& x = id_.result().x;
    for (int i = 0; i < p.mi; ++i) {
      EXPECT_GE(p.CI.row(i).dot(x) + p.ci[i], -tol * (1.0 + std::fabs(p.ci[i]))) << "row " << i;
    }
    for (int c = 0; c < kNumContacts; ++c) {
      const Vec6& w = out.wrench_sole[c];
      const ContactParams& cp = params_.contacts[c];
      EXPECT_GE(w(2), -tol);
      EXPECT_LE(std::fabs(w(0)), params_.mu * w(2) + tol);
      EXPECT_LE(std::fabs(w(1)), params_.mu * w(2) + tol);
      EXPECT_GE(-w(4), cp.x_min_m * w(2) - tol);
      EXPECT_LE(-w(4), cp.x_max_m * w(2) + tol);
      EXPECT_GE(w(3), cp.y_min_m * w(2) - tol);
      EXPECT_LE(w(3), cp.y_max_m * w(2) + tol);
    }
    for (int j = 0; j < kNumJoints; ++j) EXPECT_LE(std::fabs(out.tau_Nm[j]), params_.tau_max_Nm[j] + tol);
  }

  // M qdd + h' = [0; tau] + J' lambda checked with the RNEA instead of M and h.
  void ExpectEquationsOfMotion(const IdOutput& out, const Vec3& f_ext = Vec3::Zero()) {
    static RobotDynamics rnea;
    TangentVec lhs;
    ASSERT_EQ(rnea.InverseDynamics(q_, v_, out.qdd, &lhs), Status::kOk);
    Mat<3, kNv> jcom;
    dyn_.CoMJacobian(&jcom);
    lhs -= jcom.transpose() * f_ext;
    TangentVec rhs = TangentVec::Zero();
    rhs.tail<kNumJoints>() = out.tau_Nm;
    for (int c = 0; c < kNumContacts; ++c) {
      Mat<6, kNv> j;
      ASSERT_EQ(dyn_.FrameJacobian(params_.contacts[c].frame, &j), Status::kOk);
      rhs += j.transpose() * out.wrench_world.segment<6>(6 * c);
    }
    EXPECT_LT((lhs - rhs).cwiseAbs().maxCoeff(), 1e-6) << "N, N m";
  }

  // Repeats the solve at the same state: the change terms of Eq. 3.28 make the sequence a
  // proximal iteration that converges to the static optimum.
  void Converge(int ticks = 300) {
    for (int k = 0; k < ticks; ++k) ASSERT_EQ(id_.Solve(dyn_, q_, v_, targets_, &out_), Status::kOk);
  }

  IdParams params_;
  ConfigVec q_;
  TangentVec v_;
  RobotDynamics dyn_;
  IdTargets targets_;
  InverseDynamicsQp id_;
  IdOutput out_;
};

TEST_F(IdQpTest, DefaultsMatchTable31AndSection354) {
  const IdWeights& w = params_.weights;
  EXPECT_EQ(w.qdd, 0.1);
  EXPECT_EQ(w.com, 1.0);
  EXPECT_EQ(w.torso, 0.3);
  EXPECT_EQ(w.pelvis, 0.3);
  EXPECT_EQ(w.foot, 1.0);
  EXPECT_EQ(w.stance_foot_factor, 100.0);
  EXPECT_EQ(w.cop, 1e-4);
  EXPECT_EQ(w.weight_distribution, 0.0);
  EXPECT_EQ(w.reg_force, 1e-3);
  EXPECT_EQ(w.reg_torque, 0.0);
  EXPECT_EQ(w.d_force, 1e-2);
  EXPECT_EQ(w.d_torque, 3e-2);
  EXPECT_EQ(w.value_function, 0.0);
  const IdGains& g = params_.gains;
  EXPECT_EQ(g.torso_kp, Vec3(50, 50, 10));
  EXPECT_EQ(g.torso_kd, Vec3(5.66, 5.66, 3.16));
  EXPECT_EQ(g.swing_kp_lin, Vec3(100, 100, 70));
  EXPECT_EQ(g.swing_kd_lin, Vec3(8, 8, 13.39));
  EXPECT_EQ(g.swing_kp_ang, Vec3(50, 50, 30));
  EXPECT_EQ(g.swing_kd_ang, Vec3(11.31, 11.31, 8.76));
  EXPECT_EQ(g.joint_kp, 5.0);
  EXPECT_EQ(g.joint_kd, 2.0);
  // Sole rectangle from the model's contact points (+-0.13 x +-0.067 m) minus the 1 cm margin.
  EXPECT_NEAR(params_.contacts[0].x_min_m, -0.12, 1e-12);
  EXPECT_NEAR(params_.contacts[0].x_max_m, 0.12, 1e-12);
  EXPECT_NEAR(params_.contacts[1].y_min_m, -0.057, 1e-12);
  EXPECT_NEAR(params_.contacts[1].y_max_m, 0.057, 1e-12);
  EXPECT_EQ(params_.tau_max_Nm[model::FindJoint<RobotModel>("l_leg_kny")], 890.0);
  EXPECT_EQ(kNumVariables, RobotModel::kNv + 12);
  EXPECT_EQ(kNumInequalities, 20 + 2 * RobotModel::kNumJoints);
}

TEST_F(IdQpTest, FirstTickIsHeldBackByTheTorqueChangeTerm) {
  // With tau_prev = 0 (no Seed) the change term of Eq. 3.28 dominates the first tick.
  ASSERT_EQ(id_.Solve(dyn_, q_, v_, targets_, &out_), Status::kOk);
  EXPECT_LT(out_.wrench_world(2) + out_.wrench_world(8), 0.9 * kMg);
  ExpectConstraintsHold(out_);
  ExpectEquationsOfMotion(out_);
}

TEST_F(IdQpTest, StandingStillIsStaticAndPhysical) {
  Converge();
  EXPECT_FALSE(out_.used_fallback);
  EXPECT_NEAR(out_.wrench_world(2) + out_.wrench_world(8), kMg, 0.01 * kMg);
  EXPECT_LT(out_.qdd.cwiseAbs().maxCoeff(), 0.5) << "rad/s^2 (nearly static)";
  ExpectConstraintsHold(out_);
  ExpectEquationsOfMotion(out_);
  // 15 named terms with the defaults (value function, weight distribution, tau*, and the
  // unloaded terms of both supporting feet are off).
  EXPECT_EQ(id_.cost().terms().size(), 14u);
}

TEST_F(IdQpTest, MovingStateStillSatisfiesDynamicsAndConstraints) {
  for (int i = 0; i < kNv; ++i) v_[i] = 0.2 * std::sin(0.5 + 1.3 * i);
  ASSERT_EQ(dyn_.Update(q_, v_), Status::kOk);
  targets_.com_pos_m += Vec3(0.02, -0.03, -0.02);
  ASSERT_EQ(id_.Solve(dyn_, q_, v_, targets_, &out_), Status::kOk);
  ExpectConstraintsHold(out_);
  ExpectEquationsOfMotion(out_);
}

TEST_F(IdQpTest, ExternalForceIsCompensatedByTheContacts) {
  targets_.external_force_N = Vec3(40.0, -25.0, 0.0);
  Converge();
  const Vec3 f = out_.wrench_world.segment<3>(0) + out_.wrench_world.segment<3>(6);
  Mat<3, kNv> jcom;
  dyn_.CoMJacobian(&jcom);
  const Vec3 ma = RobotModel::kTotalMass_kg * (jcom * out_.qdd + dyn_.CoMJdotV());
  // Newton with the extra force: m a = F_contacts + F_err + m g.
  EXPECT_LT((ma - (f + targets_.external_force_N + Vec3(0, 0, -kMg))).norm(), 1e-5) << "N";
  EXPECT_NEAR(f.x(), -40.0, 2.0) << "N (nearly static)";
  ExpectEquationsOfMotion(out_, targets_.external_force_N);
}

TEST_F(IdQpTest, TorqueLimitsBind) {
  // A CoM acceleration that needs more ankle torque than allowed.
  params_.tau_max_Nm[model::FindJoint<RobotModel>("l_leg_aky")] = 20.0;
  params_.tau_max_Nm[model::FindJoint<RobotModel>("r_leg_aky")] = 20.0;
  ASSERT_EQ(id_.Configure(params_), Status::kOk);
  targets_.com_acc_mps2 = Vec3(1.0, 0.0, 0.0);
  ASSERT_EQ(id_.Solve(dyn_, q_, v_, targets_, &out_), Status::kOk);
  ExpectConstraintsHold(out_);
  EXPECT_NEAR(std::fabs(out_.tau_Nm[model::FindJoint<RobotModel>("l_leg_aky")]), 20.0, 1e-6);
}

TEST_F(IdQpTest, LiftingAFootBlendsSmoothly) {
  // The plan drops the left contact: its support factor decays with tau = 30 ms, the wrench on
  // it goes to zero, and no tick's torque change exceeds a small fraction of the total change.
  // The CoM target moves over the right sole first (its own change is not what is tested).
  targets_.com_pos_m.head<2>() = targets_.foot[1].pos_m.head<2>();
  Converge();
  const JointVec tau_start = out_.tau_Nm;
  targets_.in_contact[0] = false;
  double max_jump = 0.0;
  JointVec prev = tau_start;
  int ticks = 0;
  for (; ticks < 400 && out_.support[0] > 0.0; ++ticks) {
    ASSERT_EQ(id_.Solve(dyn_, q_, v_, targets_, &out_), Status::kOk) << "tick " << ticks;
    max_jump = std::fmax(max_jump, (out_.tau_Nm - prev).cwiseAbs().maxCoeff());
    prev = out_.tau_Nm;
    ExpectConstraintsHold(out_);
    EXPECT_LE(out_.wrench_sole[0](2), out_.support[0] * params_.fz_max_N + 1e-6);
  }
  EXPECT_EQ(out_.support[0], 0.0);
  // exp(-t / 30 ms) < 1e-3 after 207 ms.
  EXPECT_NEAR(ticks, 208, 3);
  EXPECT_LT(out_.wrench_world.head<6>().cwiseAbs().maxCoeff(), 1e-5) << "N, N m";
  const double total = (out_.tau_Nm - tau_start).cwiseAbs().maxCoeff();
  EXPECT_GT(total, 50.0) << "N m: the right leg takes the whole weight";
  // Per tick the blend moves s by at most 1 - exp(-1/30) = 3.3 %; allow twice that share.
  EXPECT_LT(max_jump, 0.066 * total) << "N m";
  // Without blending (a 0.1 ms time constant) the same change lands in one tick.
  params_.contact_blend_tau_s = 1e-4;
  ASSERT_EQ(id_.Configure(params_), Status::kOk);
  targets_.in_contact[0] = true;
  ASSERT_EQ(id_.Solve(dyn_, q_, v_, targets_, &out_), Status::kOk);
  prev = out_.tau_Nm;
  targets_.in_contact[0] = false;
  ASSERT_EQ(id_.Solve(dyn_, q_, v_, targets_, &out_), Status::kOk);
  EXPECT_GT((out_.tau_Nm - prev).cwiseAbs().maxCoeff(), 0.3 * total);
}

TEST_F(IdQpTest, QpFailureKeepsThePreviousTorques) {
  // The ID QP always has a feasible point (free fall: lambda = 0, qdd from Eq. 3.15), so the
  // failure is provoked with an iteration cap of one active-set change on a cold solver.
  // A forward CoM acceleration that puts both CoPs on their toe limits (several active rows).
  targets_.com_acc_mps2 = Vec3(3.0, 0.0, 0.0);
  Converge(50);
  ASSERT_GE(id_.result().active.size(), 2u);
  const JointVec good = out_.tau_Nm;
  params_.max_qp_iterations = 1;
  InverseDynamicsQp bad;
  ASSERT_EQ(bad.Configure(params_), Status::kOk);
  bad.Seed(good, out_.wrench_world, {1.0, 1.0});
  for (int k = 1; k <= 3; ++k) {
    const Status s = bad.Solve(dyn_, q_, v_, targets_, &out_);
    EXPECT_EQ(s, Status::kIterationLimit);
    EXPECT_TRUE(out_.used_fallback);
    EXPECT_EQ(out_.tau_Nm, good);
    EXPECT_EQ(out_.consecutive_failures, k);
    EXPECT_EQ(out_.total_failures, static_cast<std::uint64_t>(k));
    EXPECT_TRUE(out_.qdd.isZero());
  }
}

TEST_F(IdQpTest, NonFiniteInputsGiveInvalidInputAndTheFallback) {
  ASSERT_EQ(id_.Solve(dyn_, q_, v_, targets_, &out_), Status::kOk);
  const JointVec good = out_.tau_Nm;
  IdTargets t = targets_;
  t.com_pos_m.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(id_.Solve(dyn_, q_, v_, t, &out_), Status::kInvalidInput);
  EXPECT_EQ(out_.tau_Nm, good);
  TangentVec v = v_;
  v[3] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(id_.Solve(dyn_, q_, v, targets_, &out_), Status::kInvalidInput);
  EXPECT_EQ(out_.consecutive_failures, 2);
  EXPECT_EQ(id_.Solve(dyn_, q_, v_, targets_, &out_), Status::kOk);
  EXPECT_EQ(out_.consecutive_failures, 0);
  InverseDynamicsQp unconfigured;
  EXPECT_EQ(unconfigured.Solve(dyn_, q_, v_, targets_, &out_), Status::kNotReady);
  EXPECT_TRUE(out_.tau_Nm.isZero());
}

TEST_F(IdQpTest, InvalidParametersAreRejected) {
  IdParams p = params_;
  p.weights.com = -1.0;
  EXPECT_EQ(id_.Configure(p), Status::kInvalidInput);
  p = params_;
  p.mu = 0.0;
  EXPECT_EQ(ValidateIdParams(p), Status::kInvalidInput);
  p = params_;
  p.contacts[0].x_min_m = 0.2;
  EXPECT_EQ(ValidateIdParams(p), Status::kInvalidInput);
  p = params_;
  p.weights.floor_qdd = 0.0;
  EXPECT_EQ(ValidateIdParams(p), Status::kInvalidInput);
  EXPECT_EQ(MakeDefaultIdParams(&p, 0.2), Status::kInvalidInput);
  EXPECT_EQ(ValidateIdParams(params_), Status::kOk);
}

TEST_F(IdQpTest, NoAllocationsWhileSolving) {
  ASSERT_EQ(id_.Solve(dyn_, q_, v_, targets_, &out_), Status::kOk);
  test_support::AllocationCounter counter;
  for (int k = 0; k < 500; ++k) {
    targets_.com_pos_m.x() += 1e-5;
    targets_.in_contact[0] = (k / 100) % 2 == 0;
    (void)dyn_.Update(q_, v_);
    (void)id_.Solve(dyn_, q_, v_, targets_, &out_);
  }
  EXPECT_EQ(counter.allocations(), 0);
}

}  // namespace
}  // namespace fw::wbc
