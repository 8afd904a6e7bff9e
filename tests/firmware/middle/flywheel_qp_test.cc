// flywheel_qp_test.cc: the LIPFM QP data against a direct simulation of Eq. 5.5 (cost and
// flywheel angle rows), KKT optimality of its answer in those simulated terms, limits and the
// nominal fixed point.
#include "firmware/middle/flywheel_qp.h"

#include <gtest/gtest.h>

#include <memory>

#include "tests/support/alloc_counter.h"

namespace {

using fw::Mat2;
using fw::Status;
using fw::Vec2;
using fw::Vec4;
using fw::middle::FlywheelQp;
using fw::middle::FlywheelQpInput;
using fw::middle::FlywheelQpOutput;
using fw::middle::kFlywheelHorizon;
using fw::middle::kFlywheelVariables;
using fw::planner::LipFlywheelModel;
constexpr int kN = kFlywheelHorizon;

using UVec = Eigen::Matrix<double, kFlywheelVariables, 1>;

// Cost of Eq. 5.7 + 5.8 by rolling the model forward, and the angles theta_2..theta_{N+1}.
double SimulatedCost(const LipFlywheelModel& m, const Mat2& r, const FlywheelQpInput& in,
                     const UVec& u, std::array<double, kN>* theta) {
  Vec4 x = in.x1;
  double reg = 0.0;
  for (int t = 0; t < kN; ++t) {
    const Vec2 ut = u.segment<2>(2 * t);
    const Vec2 du = ut - in.u_ref[t];
    reg += du.dot(r * du);
    x = m.A() * x + m.B() * ut;
    if (theta != nullptr) (*theta)[t] = x(1);
  }
  const Vec4 e = x - in.x_terminal_ref;
  return e.dot(in.v_terminal * e) + reg;
}

class Flywheel : public ::testing::Test {
 protected:
  void SetUp() override {
    model.inertia_kgm2 = 23.0;  // coronal plane, thesis 5.3.2
    r = LipFlywheelModel::DefaultR();
    ASSERT_EQ(qp->SetModel(model, r), Status::kOk);
    in.x1 = Vec4(0.0, 0.0, 0.0, 0.0);
    for (auto& u : in.u_ref) u = Vec2(0.0, 0.0);
    in.x_terminal_ref = Vec4::Zero();
    // A plausible value Hessian (symmetric positive definite).
    Eigen::Matrix4d l;
    l << 30, 0, 0, 0, 1, 2, 0, 0, 8, 0.5, 6, 0, 0.2, 0.6, 0.1, 1.5;
    in.v_terminal = l * l.transpose();
  }
  LipFlywheelModel model;
  Mat2 r;
  std::unique_ptr<FlywheelQp> qp = std::make_unique<FlywheelQp>();
  FlywheelQpInput in;
  FlywheelQpOutput out;
};

TEST_F(Flywheel, QpDataEqualTheSimulatedProblem) {
  in.x1 = Vec4(0.02, 0.05, 0.25, -0.1);
  ASSERT_EQ(qp->Solve(in, out), Status::kOk);
  const auto& p = qp->last_problem();
  EXPECT_EQ(p.n, kFlywheelVariables);
  EXPECT_EQ(p.mi, 2 * kN);
  const Eigen::Matrix<double, kFlywheelVariables, kFlywheelVariables> g =
      p.G.selfadjointView<Eigen::Lower>();
  std::srand(3);
  double offset = NAN;
  for (int trial = 0; trial < 5; ++trial) {
    const UVec u = UVec::Random() * 20.0;
    std::array<double, kN> theta;
    const double sim = SimulatedCost(model, r, in, u, &theta);
    const double quad = u.dot(g * u) * 0.5 + p.g.head<kFlywheelVariables>().dot(u);
    // The QP objective is half the thesis cost up to a constant.
    const double c = 0.5 * sim - quad;
    if (trial == 0) offset = c;
    EXPECT_NEAR(c, offset, 1e-9 * (1.0 + std::fabs(sim)));
    for (int j = 0; j < kN; ++j) {
      const double row_lo = p.CI.row(2 * j).dot(u) + p.ci(2 * j);       // theta + max
      const double row_hi = p.CI.row(2 * j + 1).dot(u) + p.ci(2 * j + 1);  // max - theta
      EXPECT_NEAR(row_lo - in.limits.angle_max_rad, theta[j], 1e-10 * (1 + std::fabs(theta[j])));
      EXPECT_NEAR(in.limits.angle_max_rad - row_hi, theta[j], 1e-10 * (1 + std::fabs(theta[j])));
    }
  }
}

TEST_F(Flywheel, AnswerSatisfiesKktWithSimulatedGradients) {
  in.x1 = Vec4(0.03, 0.0, 0.35, 0.0);  // a sideways push: CoP and flywheel both saturate
  ASSERT_EQ(qp->Solve(in, out), Status::kOk);
  const auto& res = qp->last_result();
  UVec u = res.x.head<kFlywheelVariables>();
  // Gradient of 0.5 * simulated cost by central differences (exact for a quadratic).
  UVec grad;
  for (int i = 0; i < kFlywheelVariables; ++i) {
    UVec a = u, b = u;
    const double h = i % 2 == 0 ? 1e-4 : 1e-1;  // CoP [m], torque [N m]
    a(i) += h;
    b(i) -= h;
    grad(i) = 0.25 * (SimulatedCost(model, r, in, a, nullptr) - SimulatedCost(model, r, in, b, nullptr)) / h;
  }
  // Angle-row gradients by simulation as well: d theta_{j+1} / dU.
  Eigen::Matrix<double, 2 * kN, kFlywheelVariables> rows;
  for (int i = 0; i < kFlywheelVariables; ++i) {
    UVec a = u, b = u;
    a(i) += 1.0;
    b(i) -= 1.0;
    std::array<double, kN> ta, tb;
    SimulatedCost(model, r, in, a, &ta);
    SimulatedCost(model, r, in, b, &tb);
    for (int j = 0; j < kN; ++j) {
      rows(2 * j, i) = 0.5 * (ta[j] - tb[j]);
      rows(2 * j + 1, i) = -rows(2 * j, i);
    }
  }
  // Stationarity: grad = rows' z + z_bound, z >= 0, complementary slackness.
  const UVec rhs = rows.transpose() * res.z.head<2 * kN>() + res.z_bound.head<kFlywheelVariables>();
  EXPECT_LT((grad - rhs).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + grad.cwiseAbs().maxCoeff()));
  std::array<double, kN> theta;
  SimulatedCost(model, r, in, u, &theta);
  int active_angle = 0;
  for (int j = 0; j < kN; ++j) {
    EXPECT_GE(res.z(2 * j), 0.0);
    EXPECT_GE(res.z(2 * j + 1), 0.0);
    EXPECT_LE(std::fabs(theta[j]), in.limits.angle_max_rad + 1e-9);
    if (res.z(2 * j) > 0.0) {
      EXPECT_NEAR(theta[j], -in.limits.angle_max_rad, 1e-8);
    }
    if (res.z(2 * j + 1) > 0.0) {
      EXPECT_NEAR(theta[j], in.limits.angle_max_rad, 1e-8);
    }
    if (res.z(2 * j) > 0.0 || res.z(2 * j + 1) > 0.0) ++active_angle;
  }
  for (int t = 0; t < kN; ++t) {
    EXPECT_GE(u(2 * t), in.limits.cop_min_m - 1e-12);
    EXPECT_LE(u(2 * t), in.limits.cop_max_m + 1e-12);
    EXPECT_LE(std::fabs(u(2 * t + 1)), in.limits.torque_max_Nm + 1e-9);
  }
  // This push drives the CoP to the foot edge and uses the flywheel.
  EXPECT_NEAR(out.u_now(0), in.limits.cop_max_m, 1e-9);
  EXPECT_LT(out.u_now(1), -1.0);  // decelerating: xdd gets tau / (m z) < 0
  EXPECT_LE(out.max_abs_angle_rad, in.limits.angle_max_rad + 1e-9);
  RecordProperty("active_angle_rows", active_angle);
}

TEST_F(Flywheel, AngleLimitsBindWhenTheyAreTight) {
  in.x1 = Vec4(0.03, 0.0, 0.35, 0.0);
  in.limits.angle_max_rad = 0.05;
  ASSERT_EQ(qp->Solve(in, out), Status::kOk);
  EXPECT_NEAR(out.max_abs_angle_rad, 0.05, 1e-9);
  in.limits.angle_max_rad = 5.0;
  ASSERT_EQ(qp->Solve(in, out), Status::kOk);
  EXPECT_GT(out.max_abs_angle_rad, 0.05);
}

TEST_F(Flywheel, AtTheNominalFixedPointItReturnsTheReference) {
  ASSERT_EQ(qp->Solve(in, out), Status::kOk);
  EXPECT_LT(out.u_now.norm(), 1e-12);
  EXPECT_LT(out.x_terminal.norm(), 1e-12);
}

TEST_F(Flywheel, FailuresAreReportedWithAClampedReference) {
  auto fresh = std::make_unique<FlywheelQp>();
  in.u_ref[0] = Vec2(0.2, 500.0);
  EXPECT_EQ(fresh->Solve(in, out), Status::kNotReady);
  EXPECT_EQ(out.u_now, Vec2(0.04, 100.0));
  in.x1(2) = NAN;
  EXPECT_EQ(qp->Solve(in, out), Status::kInvalidInput);
  EXPECT_EQ(out.u_now, Vec2(0.04, 100.0));
  // The current angle beyond its limit makes the first rows infeasible.
  in.x1 = Vec4(0.0, 0.8, 0.0, 0.0);
  EXPECT_EQ(qp->Solve(in, out), Status::kInfeasible);
}

TEST_F(Flywheel, RepeatedSolvesDoNotAllocate) {
  test_support::AllocationCounter counter;
  for (int i = 0; i < 50; ++i) {
    in.x1 = Vec4(0.0, 0.0, 0.006 * i, 0.0);
    ASSERT_EQ(qp->Solve(in, out), Status::kOk);
  }
  EXPECT_EQ(counter.allocations(), 0);
}

}  // namespace
