// solver_status_test.cc: closed-form small QPs and every non-optimal status with its fallback.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/firmware/qp/solver_sizes.h"
#include "tests/firmware/qp/qp_test_support.h"

namespace {

using fw::Status;
using fw::qp::ConstraintKind;
using fw::qp::Options;
using P3 = fw::qp::Problem<3, 2, 4>;
using S3 = fw::qp::Solver<3, 2, 4>;
using R3 = fw::qp::Result<3, 2, 4>;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// min 0.5|x - a|^2 (G = I, g = -a): closed-form projections.
P3 Projection(double a0, double a1, double a2) {
  P3 p;
  p.Clear(3, 0, 0);
  p.G.setIdentity();
  p.g << -a0, -a1, -a2;
  return p;
}

TEST(QpSolverStatus, UnconstrainedMinimumIsMinusGInverseG) {
  static S3 s;
  R3 r;
  P3 p = Projection(1.0, -2.0, 3.0);
  p.G(1, 1) = 4.0;
  p.G(2, 1) = 1.0;  // lower triangle only; the upper stays 0 and must be ignored
  ASSERT_EQ(s.Solve(p, Options{}, &r), Status::kOk);
  Eigen::Matrix3d G;
  G << 1, 0, 0, 0, 4, 1, 0, 1, 1;
  const Eigen::Vector3d x = -G.inverse() * p.g;
  EXPECT_LT((r.x - x).norm(), 1e-14);
  EXPECT_NEAR(r.objective, 0.5 * x.dot(G * x) + p.g.dot(x), 1e-14);
  EXPECT_EQ(r.active.size(), 0u);
  EXPECT_FALSE(r.fallback);
}

TEST(QpSolverStatus, HalfspaceProjectionHasClosedForm) {
  static S3 s;
  R3 r;
  P3 p = Projection(1.0, 1.0, 1.0);
  p.mi = 1;
  p.CI.row(0) << -1.0, -1.0, -1.0;  // x0 + x1 + x2 <= 1
  p.ci[0] = 1.0;
  ASSERT_EQ(s.Solve(p, Options{}, &r), Status::kOk);
  // Projection of (1,1,1) on sum <= 1 is (1/3,1/3,1/3), multiplier 2/3.
  EXPECT_LT((r.x - Eigen::Vector3d::Constant(1.0 / 3.0)).norm(), 1e-15);
  EXPECT_NEAR(r.z[0], 2.0 / 3.0, 1e-15);
  ASSERT_EQ(r.active.size(), 1u);
  EXPECT_EQ(r.active[0].kind, ConstraintKind::kInequality);
  EXPECT_EQ(r.iterations, 1);
}

TEST(QpSolverStatus, BoundsClipAndSignedMultipliers) {
  static S3 s;
  R3 r;
  P3 p = Projection(2.0, -3.0, 0.5);
  p.lower.setConstant(-1.0);
  p.upper.setConstant(1.0);
  ASSERT_EQ(s.Solve(p, Options{}, &r), Status::kOk);
  EXPECT_LT((r.x - Eigen::Vector3d(1.0, -1.0, 0.5)).norm(), 1e-15);
  // G x + g = z_bound: (1 - 2, -1 + 3, 0) = (-1, 2, 0): upper active on x0, lower on x1.
  EXPECT_NEAR(r.z_bound[0], -1.0, 1e-15);
  EXPECT_NEAR(r.z_bound[1], 2.0, 1e-15);
  EXPECT_EQ(r.z_bound[2], 0.0);
  EXPECT_LT(qp_test::ComputeKkt(p, r).Max(), 1e-15);
}

TEST(QpSolverStatus, EqualityConstrainedMatchesKktSystem) {
  static S3 s;
  R3 r;
  P3 p = Projection(1.0, 2.0, 3.0);
  p.me = 2;
  p.CE.row(0) << 1.0, 1.0, 0.0;
  p.ce[0] = -1.0;
  p.CE.row(1) << 0.0, 1.0, 1.0;
  p.ce[1] = 2.0;
  ASSERT_EQ(s.Solve(p, Options{}, &r), Status::kOk);
  Eigen::Matrix<double, 5, 5> K = Eigen::Matrix<double, 5, 5>::Zero();
  K.topLeftCorner<3, 3>().setIdentity();
  K.block<3, 2>(0, 3) = -p.CE.topRows<2>().transpose();
  K.block<2, 3>(3, 0) = p.CE.topRows<2>();
  Eigen::Matrix<double, 5, 1> rhs;
  rhs << -p.g, -p.ce;
  const Eigen::Matrix<double, 5, 1> sol = K.fullPivLu().solve(rhs);
  EXPECT_LT((r.x - sol.head<3>()).norm(), 1e-14);
  EXPECT_LT((r.y - sol.tail<2>()).norm(), 1e-14);
}

TEST(QpSolverStatus, DuplicatedEqualityIsSkippedAndInconsistentOneIsInfeasible) {
  static S3 s;
  R3 r;
  P3 p = Projection(1.0, 2.0, 3.0);
  p.me = 2;
  p.CE.row(0) << 1.0, 1.0, 1.0;
  p.ce[0] = -1.0;
  p.CE.row(1) = 2.0 * p.CE.row(0);
  p.ce[1] = -2.0;
  ASSERT_EQ(s.Solve(p, Options{}, &r), Status::kOk);
  EXPECT_NEAR(r.x.sum(), 1.0, 1e-14);
  EXPECT_LT(qp_test::ComputeKkt(p, r).Max(), 1e-14);
  p.ce[1] = -3.0;  // 2 x.sum() = 3 contradicts x.sum() = 1
  EXPECT_EQ(s.Solve(p, Options{}, &r), Status::kInfeasible);
  EXPECT_TRUE(r.fallback);
}

TEST(QpSolverStatus, InfeasibleInequalitiesReportInfeasibleWithFallback) {
  static S3 s;
  R3 r;
  P3 p = Projection(0.0, 0.0, 0.0);
  ASSERT_EQ(s.Solve(p, Options{}, &r), Status::kOk);  // last good solution: 0
  p = Projection(5.0, 0.0, 0.0);
  p.mi = 2;
  p.CI.row(0) << 1.0, 0.0, 0.0;  // x0 >= 1
  p.ci[0] = -1.0;
  p.CI.row(1) << -1.0, 0.0, 0.0;  // x0 <= -1
  p.ci[1] = -1.0;
  EXPECT_EQ(s.Solve(p, Options{}, &r), Status::kInfeasible);
  EXPECT_TRUE(r.fallback);
  EXPECT_EQ(r.x, Eigen::Vector3d::Zero());  // the last optimal solution
  EXPECT_TRUE(std::isfinite(r.objective));
  EXPECT_EQ(r.active.size(), 0u);
  EXPECT_EQ(r.z, Eigen::Vector4d::Zero());
}

TEST(QpSolverStatus, CrossedBoundsAndZeroRowsAreInfeasible) {
  static S3 s;
  R3 r;
  P3 p = Projection(0.0, 0.0, 0.0);
  p.lower[1] = 2.0;
  p.upper[1] = 1.0;
  EXPECT_EQ(s.Solve(p, Options{}, &r), Status::kInfeasible);
  p = Projection(0.0, 0.0, 0.0);
  p.mi = 1;
  p.CI.row(0).setZero();
  p.ci[0] = -1.0;  // 0 >= 1
  EXPECT_EQ(s.Solve(p, Options{}, &r), Status::kInfeasible);
  p.ci[0] = 1.0;  // 0 >= -1 always holds
  EXPECT_EQ(s.Solve(p, Options{}, &r), Status::kOk);
}

TEST(QpSolverStatus, BoundsAgainstInequalityInfeasible) {
  static S3 s;
  R3 r;
  P3 p = Projection(0.0, 0.0, 0.0);
  p.upper.setConstant(1.0);
  p.mi = 1;
  p.CI.row(0) << 1.0, 1.0, 1.0;  // sum >= 4 but each <= 1
  p.ci[0] = -4.0;
  EXPECT_EQ(s.Solve(p, Options{}, &r), Status::kInfeasible);
}

TEST(QpSolverStatus, NanOrInfAnywhereIsInvalidInput) {
  static S3 s;
  R3 r;
  const P3 base = [] {
    P3 p = Projection(1.0, 1.0, 1.0);
    p.me = 1;
    p.mi = 1;
    p.CE.row(0) << 1, 0, 0;
    p.CI.row(0) << 0, 1, 0;
    return p;
  }();
  ASSERT_EQ(s.Solve(base, Options{}, &r), Status::kOk);
  const Eigen::Vector3d good = r.x;
  for (int where = 0; where < 9; ++where) {
    for (double bad : {kNan, kInf, -kInf}) {
      P3 p = base;
      switch (where) {
        case 0: p.G(1, 0) = bad; break;
        case 1: p.G(2, 2) = bad; break;
        case 2: p.g[1] = bad; break;
        case 3: p.CE(0, 2) = bad; break;
        case 4: p.ce[0] = bad; break;
        case 5: p.CI(0, 0) = bad; break;
        case 6: p.ci[0] = bad; break;
        case 7: p.lower[0] = std::isnan(bad) ? bad : kInf; break;   // +inf lower is invalid
        case 8: p.upper[0] = std::isnan(bad) ? bad : -kInf; break;  // -inf upper is invalid
      }
      EXPECT_EQ(s.Solve(p, Options{}, &r), Status::kInvalidInput) << where;
      EXPECT_TRUE(r.fallback);
      EXPECT_EQ(r.x, good) << "fallback is the last optimal solution";
      EXPECT_EQ(r.objective, 0.0);
    }
  }
  // The strictly upper triangle of G is never read, so NaN there is harmless.
  P3 p = base;
  p.G(0, 2) = kNan;
  EXPECT_EQ(s.Solve(p, Options{}, &r), Status::kOk);
}

TEST(QpSolverStatus, BadSizesAndOptionsAreInvalidInput) {
  static S3 s;
  R3 r;
  P3 p = Projection(1.0, 1.0, 1.0);
  p.n = 4;
  EXPECT_EQ(s.Solve(p, Options{}, &r), Status::kInvalidInput);
  p.n = 0;
  EXPECT_EQ(s.Solve(p, Options{}, &r), Status::kInvalidInput);
  p = Projection(1.0, 1.0, 1.0);
  p.mi = 5;
  EXPECT_EQ(s.Solve(p, Options{}, &r), Status::kInvalidInput);
  p.mi = 0;
  p.me = -1;
  EXPECT_EQ(s.Solve(p, Options{}, &r), Status::kInvalidInput);
  p.me = 0;
  Options o;
  o.regularization = kNan;
  EXPECT_EQ(s.Solve(p, o, &r), Status::kInvalidInput);
  o = Options{};
  o.max_iterations = -1;
  EXPECT_EQ(s.Solve(p, o, &r), Status::kInvalidInput);
}

TEST(QpSolverStatus, IndefiniteOrSingularGIsNotPositiveDefinite) {
  static S3 s;
  R3 r;
  s.Reset();
  P3 p = Projection(1.0, 1.0, 1.0);
  p.G(2, 2) = -1.0;
  EXPECT_EQ(s.Solve(p, Options{}, &r), Status::kNotPositiveDefinite);
  EXPECT_EQ(r.x, Eigen::Vector3d::Zero()) << "no earlier solution: fallback zero";
  p.G(2, 2) = 0.0;
  EXPECT_EQ(s.Solve(p, Options{}, &r), Status::kNotPositiveDefinite);
}

TEST(QpSolverStatus, IterationCapIsReportedAndNeverExceeded) {
  static fw::qp::Solver<30, 3, 60> s;  // capacity above the sizes in use (30, 1, 60)
  static fw::qp::Problem<30, 3, 60> p;
  fw::qp::Result<30, 3, 60> r;
  std::mt19937_64 rng(7);
  qp_test::MakeKnownProblem(rng, 30, 1, 60, 1e3, false, true, &p);
  ASSERT_EQ(s.Solve(p, Options{}, &r), Status::kOk);
  const int needed = r.iterations;
  ASSERT_GT(needed, 3);
  const Eigen::VectorXd good = r.x;
  for (int cap = 0; cap < needed; ++cap) {
    Options o;
    o.max_iterations = cap;
    EXPECT_EQ(s.Solve(p, o, &r), Status::kIterationLimit) << cap;
    EXPECT_LE(r.iterations, cap);
    EXPECT_TRUE(r.fallback);
    EXPECT_EQ(Eigen::VectorXd(r.x), good);
  }
  Options o;
  o.max_iterations = needed;
  EXPECT_EQ(s.Solve(p, o, &r), Status::kOk);
}

TEST(QpSolverStatus, SemidefiniteGSolvedWithProximalRegularisation) {
  // min -2 x0 - 3 x1 + 2 x1^2 s.t. x0 + x1 <= 2, x0 + 4 x1 <= 4, 0 <= x <= 10 (ZECEVIC2):
  // G = diag(0, 4) is singular; optimum -4.125 at (1.75, 0.25).
  static fw::qp::Solver<2, 0, 2> s;
  fw::qp::Problem<2, 0, 2> p;
  fw::qp::Result<2, 0, 2> r;
  p.Clear(2, 0, 2);
  p.G(1, 1) = 4.0;
  p.g << -2.0, -3.0;
  p.CI.row(0) << -1.0, -1.0;
  p.ci[0] = 2.0;
  p.CI.row(1) << -1.0, -4.0;
  p.ci[1] = 4.0;
  p.lower.setZero();
  p.upper.setConstant(10.0);
  EXPECT_EQ(s.Solve(p, Options{}, &r), Status::kNotPositiveDefinite);
  Options o;
  o.regularization = 1e-6;
  ASSERT_EQ(s.Solve(p, o, &r), Status::kOk);
  EXPECT_NEAR(r.objective, -4.125, 1e-9);
  EXPECT_NEAR(r.x[0], 1.75, 1e-9);
  EXPECT_NEAR(r.x[1], 0.25, 1e-9);
  EXPECT_GT(r.proximal_rounds, 1);
  o.max_proximal_rounds = 1;
  EXPECT_EQ(s.Solve(p, o, &r), Status::kIterationLimit);
}

TEST(QpSolverStatus, RuntimeSizesBelowCapacityIgnoreStaleData) {
  // The same problem solved in a larger capacity with garbage beyond n, me, mi.
  static fw::qp::Solver<8, 4, 8> big;
  fw::qp::Problem<8, 4, 8> pb;
  fw::qp::Result<8, 4, 8> rb;
  static S3 small;
  R3 rs;
  P3 p = Projection(1.0, 2.0, -1.0);
  p.me = 1;
  p.CE.row(0) << 1, 1, 1;
  p.ce[0] = -0.5;
  p.mi = 1;
  p.CI.row(0) << 1, -1, 0;
  p.ci[0] = 0.2;
  ASSERT_EQ(small.Solve(p, Options{}, &rs), Status::kOk);
  pb.G.setConstant(kNan);
  pb.CE.setConstant(kNan);
  pb.CI.setConstant(kNan);
  pb.g.setConstant(kNan);
  pb.lower.setConstant(kNan);
  pb.upper.setConstant(kNan);
  pb.ce.setConstant(kNan);
  pb.ci.setConstant(kNan);
  pb.n = 3;
  pb.me = 1;
  pb.mi = 1;
  pb.G.topLeftCorner<3, 3>() = p.G;
  pb.g.head<3>() = p.g;
  pb.CE.block<1, 3>(0, 0) = p.CE.row(0);
  pb.ce[0] = p.ce[0];
  pb.CI.block<1, 3>(0, 0) = p.CI.row(0);
  pb.ci[0] = p.ci[0];
  pb.lower.head<3>() = p.lower;
  pb.upper.head<3>() = p.upper;
  ASSERT_EQ(big.Solve(pb, Options{}, &rb), Status::kOk);
  EXPECT_LT((rb.x.head<3>() - rs.x).norm(), 1e-14);
  EXPECT_TRUE(rb.x.tail<5>().isZero(0.0));
}

}  // namespace
