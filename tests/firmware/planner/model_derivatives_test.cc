// model_derivatives_test.cc: analytical Jacobians and Hessians of the CoM models versus central
// finite differences, and the LIPFM matrices versus Eq. 5.5 entry by entry.
#include <gtest/gtest.h>

#include "firmware/planner/lip_flywheel_model.h"
#include "firmware/planner/lipm_model.h"
#include "firmware/planner/point_mass_model.h"

namespace {

using fw::planner::LipFlywheelModel;
using fw::planner::LipmModel;
using fw::planner::PointMassModel;

// Central-difference Jacobians of Step; step h in the variable's own units.
template <class Model>
void FiniteDifferenceJacobians(const Model& m, const typename Model::State& x,
                               const typename Model::Control& u, typename Model::StateMat& fx,
                               typename Model::InputMat& fu, double h) {
  for (int j = 0; j < Model::kNx; ++j) {
    typename Model::State xp = x, xm = x;
    xp(j) += h;
    xm(j) -= h;
    fx.col(j) = (m.Step(xp, u) - m.Step(xm, u)) / (2 * h);
  }
  for (int j = 0; j < Model::kNu; ++j) {
    typename Model::Control up = u, um = u;
    up(j) += h;
    um(j) -= h;
    fu.col(j) = (m.Step(x, up) - m.Step(x, um)) / (2 * h);
  }
}

PointMassModel::State SomeState() {
  PointMassModel::State x;
  x << 0.13, -0.07, 0.91, 0.4, -0.25, 0.08;
  return x;
}
PointMassModel::Control SomeControl() {
  PointMassModel::Control u;
  u << 0.05, 0.02, 1900.0;
  return u;
}

TEST(PointMassModel, StepMatchesEquation21WithEuler) {
  PointMassModel m;
  const auto x = SomeState();
  const auto u = SomeControl();
  const auto next = m.Step(x, u);
  const double xdd = (x(0) - u(0)) * u(2) / (m.mass_kg * x(2));
  const double ydd = (x(1) - u(1)) * u(2) / (m.mass_kg * x(2));
  const double zdd = u(2) / m.mass_kg - m.gravity_mps2;
  EXPECT_DOUBLE_EQ(next(0), x(0) + m.dt_s * x(3));
  EXPECT_DOUBLE_EQ(next(2), x(2) + m.dt_s * x(5));
  EXPECT_DOUBLE_EQ(next(3), x(3) + m.dt_s * xdd);
  EXPECT_DOUBLE_EQ(next(4), x(4) + m.dt_s * ydd);
  EXPECT_DOUBLE_EQ(next(5), x(5) + m.dt_s * zdd);
}

TEST(PointMassModel, JacobiansMatchFiniteDifferences) {
  PointMassModel m;
  PointMassModel::StateMat fx, fx_fd;
  PointMassModel::InputMat fu, fu_fd;
  m.Linearize(SomeState(), SomeControl(), fx, fu);
  FiniteDifferenceJacobians(m, SomeState(), SomeControl(), fx_fd, fu_fd, 1e-5);
  // Step is at most quadratic in each variable's neighbourhood: central differences with
  // h = 1e-5 are accurate to ~1e-10 (rounding); 1e-8 absolute is a meaningful bound.
  EXPECT_LT((fx - fx_fd).cwiseAbs().maxCoeff(), 1e-8) << fx << "\n\n" << fx_fd;
  EXPECT_LT((fu - fu_fd).cwiseAbs().maxCoeff(), 1e-8) << fu << "\n\n" << fu_fd;
}

TEST(PointMassModel, HessiansMatchFiniteDifferencesOfJacobians) {
  PointMassModel m;
  const auto x = SomeState();
  const auto u = SomeControl();
  const double h = 1e-6;
  for (int i = 0; i < PointMassModel::kNx; ++i) {
    PointMassModel::StateMat hxx;
    PointMassModel::GainMat hux;
    PointMassModel::ControlMat huu;
    m.ComponentHessian(x, u, i, hxx, hux, huu);
    // Joint variable w = (X, u): d/dw_j of row i of the Jacobian [fx fu].
    fw::Mat<9, 9> full_fd;
    for (int j = 0; j < 9; ++j) {
      PointMassModel::State xp = x, xm = x;
      PointMassModel::Control up = u, um = u;
      const double hj = j == 8 ? 1.0 : h;  // Fz is O(1e3) N: a larger step keeps rounding low
      if (j < 6) {
        xp(j) += hj;
        xm(j) -= hj;
      } else {
        up(j - 6) += hj;
        um(j - 6) -= hj;
      }
      PointMassModel::StateMat fxp, fxm;
      PointMassModel::InputMat fup, fum;
      m.Linearize(xp, up, fxp, fup);
      m.Linearize(xm, um, fxm, fum);
      full_fd.block<1, 6>(j, 0) = (fxp.row(i) - fxm.row(i)) / (2 * hj);
      full_fd.block<1, 3>(j, 6) = (fup.row(i) - fum.row(i)) / (2 * hj);
    }
    fw::Mat<9, 9> full;
    full.block<6, 6>(0, 0) = hxx;
    full.block<3, 6>(6, 0) = hux;
    full.block<6, 3>(0, 6) = hux.transpose();
    full.block<3, 3>(6, 6) = huu;
    const double scale = 1.0 + full.cwiseAbs().maxCoeff();
    EXPECT_LT((full - full_fd).cwiseAbs().maxCoeff() / scale, 1e-7)
        << "component " << i << "\n" << full << "\n\n" << full_fd;
  }
}

TEST(PointMassModel, ContractionIsCostateWeightedSumOfComponentHessians) {
  PointMassModel m;
  PointMassModel::State lambda;
  lambda << 0.3, -1.2, 2.0, 5.0, -7.0, 0.4;
  PointMassModel::StateMat hxx, sxx = PointMassModel::StateMat::Zero(), cxx;
  PointMassModel::GainMat hux, sux = PointMassModel::GainMat::Zero(), cux;
  PointMassModel::ControlMat huu, suu = PointMassModel::ControlMat::Zero(), cuu;
  m.ContractSecondOrder(SomeState(), SomeControl(), lambda, hxx, hux, huu);
  for (int i = 0; i < 6; ++i) {
    m.ComponentHessian(SomeState(), SomeControl(), i, cxx, cux, cuu);
    sxx += lambda(i) * cxx;
    sux += lambda(i) * cux;
    suu += lambda(i) * cuu;
  }
  EXPECT_LT((hxx - sxx).norm(), 1e-15);
  EXPECT_LT((hux - sux).norm(), 1e-15);
  EXPECT_LT((huu - suu).norm(), 1e-15);
  EXPECT_GT(hxx.norm(), 0.0);
}

TEST(PointMassModel, DesiredPointIsAnEquilibrium) {
  PointMassModel m;
  PointMassModel::State xd;
  PointMassModel::Control ud;
  m.Desired(fw::Vec2(0.4, -0.2), 1.05, xd, ud);
  EXPECT_LT((m.Step(xd, ud) - xd).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(ud(2), m.mass_kg * m.gravity_mps2);
  EXPECT_FALSE(m.StateAdmissible(PointMassModel::State::Zero()));  // z = 0: singular
}

TEST(PointMassModel, DefaultWeightsAreEquation25) {
  const auto q = PointMassModel::DefaultQ();
  const auto r = PointMassModel::DefaultR();
  EXPECT_DOUBLE_EQ(q(0, 0), 1e-4);
  EXPECT_DOUBLE_EQ(q(1, 1), 1e-4);
  EXPECT_DOUBLE_EQ(q(2, 2), 10.0);
  EXPECT_DOUBLE_EQ(q(3, 3), 1e-2);
  EXPECT_DOUBLE_EQ(q(5, 5), 1e-2);
  EXPECT_DOUBLE_EQ(r(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(r(2, 2), 1e-6);
  EXPECT_DOUBLE_EQ(q.sum(), 1e-4 * 2 + 10.0 + 3e-2);
}

TEST(LipmModel, JacobiansMatchFiniteDifferencesAndAreConstant) {
  LipmModel m;
  LipmModel::State x;
  x << 0.1, -0.3, 0.5, 0.2;
  LipmModel::Control u(0.02, -0.1);
  LipmModel::StateMat fx, fx_fd;
  LipmModel::InputMat fu, fu_fd;
  m.Linearize(x, u, fx, fu);
  FiniteDifferenceJacobians(m, x, u, fx_fd, fu_fd, 1e-4);
  EXPECT_LT((fx - fx_fd).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((fu - fu_fd).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_DOUBLE_EQ(fx(2, 0), m.dt_s * 9.81 / 0.88);
  // Linear: Step(x, u) = fx x + fu u exactly.
  EXPECT_LT((m.Step(x, u) - (fx * x + fu * u)).norm(), 1e-15);
}

TEST(LipFlywheelModel, MatricesAreEquation55) {
  LipFlywheelModel m;
  m.mass_kg = 97.0;
  m.com_height_m = 0.85;
  m.inertia_kgm2 = 11.0;
  const auto a = m.A();
  const auto b = m.B();
  const double dt = m.dt_s, g = m.gravity_mps2, z = m.com_height_m;
  fw::Mat<4, 4> a_ref;
  a_ref << 1, 0, dt, 0, 0, 1, 0, dt, g * dt / z, 0, 1, 0, 0, 0, 0, 1;
  fw::Mat<4, 2> b_ref;
  b_ref << 0, 0, 0, 0, -g * dt / z, dt / (97.0 * z), 0, dt / 11.0;
  EXPECT_EQ(a, a_ref);
  EXPECT_EQ(b, b_ref);
  LipFlywheelModel::StateMat fx, fx_fd;
  LipFlywheelModel::InputMat fu, fu_fd;
  LipFlywheelModel::State x(0.1, 0.2, -0.3, 0.4);
  LipFlywheelModel::Control u(0.01, 30.0);
  m.Linearize(x, u, fx, fu);
  FiniteDifferenceJacobians(m, x, u, fx_fd, fu_fd, 1e-3);
  EXPECT_LT((fx - fx_fd).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((fu - fu_fd).cwiseAbs().maxCoeff(), 1e-10);
  const auto q = LipFlywheelModel::DefaultQ();
  const auto r = LipFlywheelModel::DefaultR();
  EXPECT_DOUBLE_EQ(q(0, 0), 10.0);
  EXPECT_DOUBLE_EQ(q(2, 2), 1.0);
  EXPECT_DOUBLE_EQ(r(0, 0), 1000.0);
  EXPECT_DOUBLE_EQ(r(1, 1), 0.01);
}

}  // namespace
