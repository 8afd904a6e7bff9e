// id_terms_test.cc: every cost term of the inverse dynamics QP in isolation (thesis 3.5.2): a QP
// with only that term (plus the identity floor, 1e-3 on qdd and 1e-5 on lambda, and where a
// term alone does not decide the load, the CoM term) yields the acceleration or wrench the term
// asks for, while the floating-base equalities hold.
#include <gtest/gtest.h>

#include <string_view>

#include "firmware/wbc/inverse_dynamics.h"
#include "firmware/wbc/so3_error.h"
#include "tests/firmware/wbc/wbc_test_support.h"

namespace fw::wbc {
namespace {

class IdTermTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(MakeDefaultIdParams(&params_), Status::kOk);
    params_.weights = test::NoTerms();
    test::StandingState(&q_, &v_);
    ASSERT_EQ(dyn_.Update(q_, v_), Status::kOk);
    targets_ = test::HoldTargets(dyn_, params_, q_);
  }
  // Solves with the current params/targets; expects an optimal QP.
  const IdOutput& Run() {
    EXPECT_EQ(id_.Configure(params_), Status::kOk);
    EXPECT_EQ(id_.Solve(dyn_, q_, v_, targets_, &out_), Status::kOk);
    // Floating-base rows (Eq. 3.16) hold: M_u qdd + h_u = J_u' lambda.
    const IdProblem& p = id_.problem();
    const Vec<6> eq = p.CE.topRows<6>() * id_.result().x + p.ce.head<6>();
    EXPECT_LT(eq.cwiseAbs().maxCoeff(), 1e-7) << "equality residual, N / N m";
    return out_;
  }
  // [a_origin; alpha] of a frame from the solution (world axes).
  Vec6 FrameAcc(int frame) const {
    Mat<6, kNv> j;
    Vec6 jdv;
    (void)dyn_.FrameJacobian(frame, &j);
    (void)dyn_.FrameJdotV(frame, &jdv);
    return j * out_.qdd + jdv;
  }
  // Torques and wrenches that hold the robot still: the default QP at this state, converged.
  void StaticSolution(JointVec* tau, WrenchVec* wrench) {
    IdParams p;
    ASSERT_EQ(MakeDefaultIdParams(&p), Status::kOk);
    static InverseDynamicsQp id;
    ASSERT_EQ(id.Configure(p), Status::kOk);
    IdOutput o;
    for (int k = 0; k < 300; ++k) ASSERT_EQ(id.Solve(dyn_, q_, v_, targets_, &o), Status::kOk);
    *tau = o.tau_Nm;
    *wrench = o.wrench_world;
  }
  // A torque change on the leg joints only (the arms' light links would need huge accelerations
  // to follow an arbitrary torque, which the qdd floor then resists).
  static JointVec LegPerturbation(double scale_Nm) {
    JointVec d = JointVec::Zero();
    for (int j = 0; j < kNumJoints; ++j) {
      const std::string_view name = RobotModel::kJoints[static_cast<std::size_t>(j)].name;
      if (name.find("_leg_") != std::string_view::npos) d[j] = scale_Nm * std::cos(0.7 * j);
    }
    return d;
  }
  Vec3 ComAcc() const {
    Mat<3, kNv> j;
    dyn_.CoMJacobian(&j);
    return j * out_.qdd + dyn_.CoMJdotV();
  }

  IdParams params_;
  ConfigVec q_;
  TangentVec v_;
  RobotDynamics dyn_;
  IdTargets targets_;
  InverseDynamicsQp id_;
  IdOutput out_;
};

TEST_F(IdTermTest, ComAccelerationTracksTheDesiredAcceleration) {
  params_.weights.com = 1.0;
  params_.gains.com_kp.setZero();
  params_.gains.com_kd.setZero();
  targets_.com_acc_mps2 = Vec3(0.4, -0.3, 0.6);
  Run();
  EXPECT_NEAR((ComAcc() - targets_.com_acc_mps2).norm(), 0.0, 1e-4) << "m/s^2";
  EXPECT_GT(id_.term_weight(IdTerm::kCom), 0.0);
  EXPECT_EQ(id_.term_weight(IdTerm::kPelvis), 0.0);
  // Newton: the contact forces carry m (g + a).
  const Vec3 f = out_.wrench_world.segment<3>(0) + out_.wrench_world.segment<3>(6);
  EXPECT_NEAR((f - RobotModel::kTotalMass_kg * (targets_.com_acc_mps2 + Vec3(0, 0, 9.81))).norm(), 0.0, 0.05) << "N";
}

TEST_F(IdTermTest, ComPdUsesThePositionAndVelocityErrors) {
  params_.weights.com = 1.0;
  params_.gains.com_kp = Vec3(10.0, 20.0, 30.0);
  params_.gains.com_kd.setZero();
  targets_.com_pos_m = dyn_.CoM() + Vec3(0.01, -0.02, 0.005);
  Run();
  EXPECT_NEAR((ComAcc() - Vec3(0.1, -0.4, 0.15)).norm(), 0.0, 1e-4) << "m/s^2, Eq. 3.19";
}

TEST_F(IdTermTest, AngularMomentumRateTracksTheDesiredRate) {
  params_.weights.angular_momentum = 1.0;
  params_.gains.angular_momentum_kd = 0.0;
  targets_.angular_momentum_rate_Nm = Vec3(6.0, -4.0, 2.0);
  Run();
  const Vec3 ldot = dyn_.Cmm().bottomRows<3>() * out_.qdd + dyn_.CmmDotV().tail<3>();
  EXPECT_NEAR((ldot - targets_.angular_momentum_rate_Nm).norm(), 0.0, 1e-4) << "N m";
}

TEST_F(IdTermTest, PelvisOrientationTracksAngularAcceleration) {
  params_.weights.pelvis = 1.0;
  params_.gains.pelvis_kp = Vec3(50.0, 50.0, 10.0);
  params_.gains.pelvis_kd.setZero();
  // Desired: the current pelvis rotated 0.02 rad about world x: alpha* = R_d (Kp o R_d' e).
  const Mat3 r0 = targets_.pelvis.rot;
  targets_.pelvis.rot = Eigen::AngleAxisd(0.02, Vec3::UnitX()).toRotationMatrix() * r0;
  targets_.pelvis.angacc_radps2 = Vec3(0.0, 0.3, 0.0);
  Run();
  const Mat3& rd = targets_.pelvis.rot;
  const Vec3 expected = rd * params_.gains.pelvis_kp.cwiseProduct(rd.transpose() * Vec3(0.02, 0, 0)) + Vec3(0, 0.3, 0);
  EXPECT_NEAR((FrameAcc(params_.pelvis_frame).tail<3>() - expected).norm(), 0.0, 1e-4) << "rad/s^2";
}

TEST_F(IdTermTest, TorsoOrientationTracksAngularAcceleration) {
  ASSERT_GE(params_.torso_frame, 0);
  params_.weights.torso = 1.0;
  params_.gains.torso_kp.setZero();
  params_.gains.torso_kd.setZero();
  targets_.torso.angacc_radps2 = Vec3(-0.5, 0.2, 0.8);
  Run();
  EXPECT_NEAR((FrameAcc(params_.torso_frame).tail<3>() - targets_.torso.angacc_radps2).norm(), 0.0, 1e-4);
}

TEST_F(IdTermTest, SwingFootTracksItsAccelerationAndCarriesNoWrench) {
  params_.weights.foot = 1.0;
  params_.weights.com = 1.0;  // something must carry the robot: the CoM term, free-standing
  params_.gains.swing_kp_lin.setZero();
  params_.gains.swing_kd_lin.setZero();
  params_.gains.swing_kp_ang.setZero();
  params_.gains.swing_kd_ang.setZero();
  targets_.in_contact[0] = false;  // left foot swings (support starts at 0: first tick)
  targets_.foot[0].acc_mps2 = Vec3(0.5, 0.0, 1.5);
  targets_.foot[0].angacc_radps2 = Vec3(0.2, -0.1, 0.0);
  Run();
  EXPECT_EQ(out_.support[0], 0.0);
  const Vec6 a = FrameAcc(params_.contacts[0].frame);
  EXPECT_NEAR((a.head<3>() - targets_.foot[0].acc_mps2).norm(), 0.0, 1e-3) << "m/s^2";
  EXPECT_NEAR((a.tail<3>() - targets_.foot[0].angacc_radps2).norm(), 0.0, 1e-3) << "rad/s^2";
  EXPECT_LT(out_.wrench_world.head<6>().head<5>().cwiseAbs().maxCoeff(), 1e-6) << "swing wrench, N / N m";
  EXPECT_NEAR(out_.wrench_world(8), RobotModel::kTotalMass_kg * 9.81, 1.0) << "all weight on the right foot, N";
}

TEST_F(IdTermTest, StanceFootIsHeldAtZeroAccelerationWhateverItsTarget) {
  params_.weights.foot = 1.0;
  params_.weights.stance_foot_factor = 100.0;
  targets_.foot[1].acc_mps2 = Vec3(3.0, 3.0, 3.0);  // ignored in stance (3.5.2: xdd* = 0)
  Run();
  EXPECT_EQ(out_.support[1], 1.0);
  EXPECT_EQ(id_.term_weight(IdTerm::kRightFoot), 100.0);
  EXPECT_LT(FrameAcc(params_.contacts[1].frame).norm(), 1e-4);
  EXPECT_LT(FrameAcc(params_.contacts[0].frame).norm(), 1e-4);
}

TEST_F(IdTermTest, CopTermPlacesEachFootsCop) {
  params_.weights.com = 1.0;
  params_.weights.cop = 1.0;
  targets_.cop_sole_m[0] = Vec2(0.03, -0.02);
  targets_.cop_sole_m[1] = Vec2(-0.05, 0.01);
  Run();
  for (int c = 0; c < 2; ++c) {
    EXPECT_GT(out_.wrench_sole[c](2), 100.0);
    EXPECT_NEAR((out_.cop_sole_m[c] - targets_.cop_sole_m[c]).norm(), 0.0, 1e-5) << "foot " << c << ", m";
  }
}

TEST_F(IdTermTest, WeightDistributionSplitsTheNormalForce) {
  params_.weights.com = 1.0;
  params_.weights.weight_distribution = 1.0;
  targets_.weight_left = 0.7;
  Run();
  const double fl = out_.wrench_world(2), fr = out_.wrench_world(8);
  EXPECT_NEAR(fl / (fl + fr), 0.7, 1e-5);
}

TEST_F(IdTermTest, JointAccelerationFollowsTheJointPd) {
  params_.weights.qdd = 1.0;
  params_.gains.joint_kp = 5.0;
  params_.gains.joint_kd = 2.0;
  JointVec dq;
  for (int j = 0; j < kNumJoints; ++j) dq[j] = 0.01 * std::sin(1.0 + j);
  targets_.joint_q_ref_rad += dq;
  targets_.joint_qd_ref_radps = 0.5 * dq;
  Run();
  const JointVec expected = 5.0 * dq + 2.0 * 0.5 * dq;
  EXPECT_LT((out_.qdd.tail<kNumJoints>() - expected).cwiseAbs().maxCoeff(), 1e-5) << "rad/s^2";
}

TEST_F(IdTermTest, WrenchRegularisationGivesEachFootItsShareOfTheWeight) {
  params_.weights.reg_force = 1.0;
  targets_.weight_left = 0.3;
  Run();
  const double mg = RobotModel::kTotalMass_kg * 9.81;
  WrenchVec expected = WrenchVec::Zero();
  expected(2) = 0.3 * mg;
  expected(8) = 0.7 * mg;
  EXPECT_LT((out_.wrench_world - expected).cwiseAbs().maxCoeff(), 1e-3) << "N, N m";
}

TEST_F(IdTermTest, UnloadedContactWrenchIsZero) {
  params_.weights.com = 1.0;
  params_.weights.unloaded_contact = 1.0;
  targets_.in_contact[1] = false;
  Run();
  EXPECT_EQ(id_.term_weight(IdTerm::kRightBlend), 1.0);
  EXPECT_EQ(id_.term_weight(IdTerm::kLeftBlend), 0.0);
  EXPECT_LT(out_.wrench_world.tail<6>().cwiseAbs().maxCoeff(), 1e-6);
}

TEST_F(IdTermTest, TorqueRegularisationReachesTheTorqueTarget) {
  JointVec tau_static;
  WrenchVec w_static;
  StaticSolution(&tau_static, &w_static);
  params_.weights.reg_torque = 1.0;
  targets_.tau_ref_Nm = tau_static + LegPerturbation(5.0);
  Run();
  // The floor on qdd (it resists the accelerations the target implies) costs below 0.1 % of
  // the 5 N m change.
  EXPECT_LT((out_.tau_Nm - targets_.tau_ref_Nm).cwiseAbs().maxCoeff(), 5e-3) << "N m";
}

TEST_F(IdTermTest, TorqueAndWrenchChangeTermsReproduceThePreviousTick) {
  params_.weights.d_torque = 1.0;
  params_.weights.d_force = 1.0;
  JointVec tau_static;
  WrenchVec w_prev;
  StaticSolution(&tau_static, &w_prev);
  const JointVec tau_prev = tau_static + LegPerturbation(3.0);
  w_prev(0) += 15.0;
  w_prev(4) += 5.0;
  ASSERT_EQ(id_.Configure(params_), Status::kOk);
  id_.Seed(tau_prev, w_prev, {1.0, 1.0});
  ASSERT_EQ(id_.Solve(dyn_, q_, v_, targets_, &out_), Status::kOk);
  // Within 3 % of the changes (3 N m, 15 N, 5 N m): the qdd floor resists the accelerations.
  EXPECT_LT((out_.tau_Nm - tau_prev).cwiseAbs().maxCoeff(), 0.1) << "N m";
  EXPECT_LT((out_.wrench_world - w_prev).cwiseAbs().maxCoeff(), 0.1) << "N, N m";
}

TEST_F(IdTermTest, ValueFunctionTermMinimisesTheNextCostToGo) {
  params_.weights.value_function = 1.0;
  // V' (upper triangular, well scaled), set point 2 mm ahead moving forward at 1 mm/s, so the
  // one-tick optimum (about (xdot* - xdot) / dt) stays within the contact limits.
  Mat6 vs = Mat6::Zero();
  for (int i = 0; i < 6; ++i) {
    for (int j = i; j < 6; ++j) vs(i, j) = (i == j ? 3000.0 : 400.0 * std::sin(i + 2.0 * j));
  }
  targets_.value_sqrt = vs;
  Vec6 xs;
  xs << dyn_.CoM() + Vec3(0.002, -0.001, 0.0), Vec3(0.001, -0.0005, 0.0002);
  targets_.value_setpoint = xs;
  Run();
  // Independent closed form: a = argmin |V' (B a + X0 - X*)|^2, B = [dt^2/2 I; dt I], v = 0.
  const double dt = params_.dt_s;
  Mat<6, 3> b = Mat<6, 3>::Zero();
  b.topRows<3>() = 0.5 * dt * dt * Mat3::Identity();
  b.bottomRows<3>() = dt * Mat3::Identity();
  Vec6 x0;
  x0 << dyn_.CoM(), Vec3::Zero();
  const Mat<6, 3> a = vs * b;
  const Vec3 expected = (a.transpose() * a).ldlt().solve(a.transpose() * (vs * (xs - x0)));
  EXPECT_NEAR((ComAcc() - expected).norm(), 0.0, 1e-3 * expected.norm()) << "m/s^2";
  EXPECT_GT(expected.norm(), 0.5);
}

TEST_F(IdTermTest, ZeroWeightsLeaveOnlyTheFloor) {
  Run();
  int active = 0;
  for (int t = 0; t < kNumIdTerms; ++t) active += id_.term_weight(static_cast<IdTerm>(t)) > 0.0;
  EXPECT_EQ(active, 2);
  EXPECT_EQ(id_.cost().terms().size(), 2u);
}

}  // namespace
}  // namespace fw::wbc
