// least_squares_cost_test.cc: the block-wise cost equals 0.5|A x - b|^2 of the stacked Eq. 3.7.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "firmware/qp/least_squares_cost.h"
#include "tests/firmware/qp/solver_sizes.h"

namespace {

TEST(LeastSquaresCost, MatchesStackedMatrixAndItsLeastSquaresSolution) {
  constexpr int kN = 10;
  static fw::qp::LeastSquaresCost<kN, 4> cost;
  cost.Reset(kN);
  const fw::Mat<7, kN> A0 = fw::Mat<7, kN>::Random();
  const fw::Vec<7> b0 = fw::Vec<7>::Random();
  const fw::Mat<3, 4> A1 = fw::Mat<3, 4>::Random();
  const fw::Vec<3> b1 = fw::Vec<3>::Random();
  const fw::Vec<kN> target = fw::Vec<kN>::Random();
  ASSERT_EQ(cost.Add("task", 3.0, A0, b0), fw::Status::kOk);
  ASSERT_EQ(cost.Add("sub", 0.5, A1, b1, 5), fw::Status::kOk);
  ASSERT_EQ(cost.AddIdentity("reg", 0.1, target), fw::Status::kOk);
  // The stacked form of Eq. 3.7.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(7 + 3 + kN, kN);
  Eigen::VectorXd b(7 + 3 + kN);
  A.topRows(7) = 3.0 * A0;
  b.head(7) = 3.0 * b0;
  A.block(7, 5, 3, 4) = 0.5 * A1;
  b.segment(7, 3) = 0.5 * b1;
  A.bottomRows(kN) = 0.1 * Eigen::MatrixXd::Identity(kN, kN);
  b.tail(kN) = 0.1 * target;
  static fw::qp::Problem<kN, 0, 0> p;
  p.Clear(kN, 0, 0);
  ASSERT_EQ(cost.CopyTo(&p), fw::Status::kOk);
  const Eigen::MatrixXd G = A.transpose() * A;
  EXPECT_LT((p.G - G).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((p.g + A.transpose() * b).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_NEAR(p.objective_constant, 0.5 * b.squaredNorm(), 1e-13);
  // Solving the QP gives the least-squares solution and residual.
  static fw::qp::Solver<kN, 0, 0> s;
  fw::qp::Result<kN, 0, 0> r;
  ASSERT_EQ(s.Solve(p, fw::qp::Options{}, &r), fw::Status::kOk);
  const Eigen::VectorXd xls = A.colPivHouseholderQr().solve(b);
  EXPECT_LT((r.x - xls).norm(), 1e-12);
  EXPECT_NEAR(r.objective, 0.5 * (A * xls - b).squaredNorm(), 1e-12);
  ASSERT_EQ(cost.terms().size(), 3u);
  EXPECT_STREQ(cost.terms()[1].name, "sub");
  EXPECT_EQ(cost.terms()[1].first_column, 5);
  EXPECT_EQ(cost.terms()[1].columns, 4);
}

TEST(LeastSquaresCost, RejectsBadShapesNonFiniteDataAndOverflow) {
  static fw::qp::LeastSquaresCost<6, 2> cost;
  cost.Reset(6);
  const fw::Mat<2, 4> A = fw::Mat<2, 4>::Ones();
  const fw::Vec<2> b = fw::Vec<2>::Ones();
  const fw::Vec<3> b3 = fw::Vec<3>::Ones();
  const int three = 3;  // a runtime-sized b (a fixed-size mismatch does not even compile)
  EXPECT_EQ(cost.Add("wrong rows", 1.0, A, b3.head(three)), fw::Status::kInvalidInput);
  EXPECT_EQ(cost.Add("past the end", 1.0, A, b, 3), fw::Status::kInvalidInput);
  fw::Vec<2> nan_b = b;
  nan_b[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(cost.Add("nan", 1.0, A, nan_b), fw::Status::kInvalidInput);
  EXPECT_EQ(cost.Add("inf weight", std::numeric_limits<double>::infinity(), A, b), fw::Status::kInvalidInput);
  EXPECT_TRUE(cost.G_lower().isZero(0.0)) << "rejected terms add nothing";
  EXPECT_EQ(cost.Add("a", 1.0, A, b), fw::Status::kOk);
  EXPECT_EQ(cost.Add("b", 1.0, A, b, 2), fw::Status::kOk);
  const fw::Mat<6, 6> before = cost.G_lower();
  EXPECT_EQ(cost.Add("c", 1.0, A, b), fw::Status::kCapacityExceeded);
  EXPECT_EQ(cost.G_lower(), before);
  static fw::qp::Problem<6, 0, 0> wrong_n;
  wrong_n.Clear(5, 0, 0);
  EXPECT_EQ(cost.CopyTo(&wrong_n), fw::Status::kInvalidInput);
}

}  // namespace
