// allocation_test.cc: solving (optimal, infeasible, capped, invalid) and building costs allocate
// nothing (tests/support/alloc_counter.h counts every malloc and operator new).
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "firmware/qp/least_squares_cost.h"
#include "tests/firmware/qp/solver_sizes.h"
#include "tests/firmware/qp/qp_test_support.h"
#include "tests/support/alloc_counter.h"

namespace {

using Problem = fw::qp::Problem<48, 6, 90>;

// The workspace of the ID-sized instance, as quoted in the README (bytes, x86-64 and aarch64).
static_assert(sizeof(fw::qp::Solver<48, 6, 90>) == 119440, "update the README's workspace size");

TEST(QpAllocation, SolvesOfEveryStatusAllocateNothing) {
  static fw::qp::Solver<48, 6, 90> solver;
  static fw::qp::Result<48, 6, 90> result;
  std::mt19937_64 rng(41);
  std::vector<Problem> problems(40);
  for (std::size_t i = 0; i < problems.size(); ++i) {
    qp_test::MakeKnownProblem(rng, 48, 6, 90, 1e6, i % 2 == 0, true, &problems[i]);
  }
  problems[5].G(3, 2) = std::numeric_limits<double>::quiet_NaN();     // invalid input
  problems[7].lower[0] = 1.0;                                          // infeasible bounds
  problems[7].upper[0] = 0.0;
  problems[9].G(4, 4) = -1.0;                                          // not positive definite
  int statuses[32] = {};
  test_support::AllocationCounter counter;
  for (int round = 0; round < 5; ++round) {
    for (std::size_t i = 0; i < problems.size(); ++i) {
      fw::qp::Options o;
      o.warm_start = round % 2 == 1;
      if (i == 11) o.max_iterations = 2;  // iteration limit
      statuses[static_cast<int>(solver.Solve(problems[i], o, &result))]++;
    }
  }
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_GT(statuses[static_cast<int>(fw::Status::kOk)], 0);
  EXPECT_GT(statuses[static_cast<int>(fw::Status::kInvalidInput)], 0);
  EXPECT_GT(statuses[static_cast<int>(fw::Status::kInfeasible)], 0);
  EXPECT_GT(statuses[static_cast<int>(fw::Status::kNotPositiveDefinite)], 0);
  EXPECT_GT(statuses[static_cast<int>(fw::Status::kIterationLimit)], 0);
}

TEST(QpAllocation, CostBuilderAllocatesNothing) {
  static fw::qp::LeastSquaresCost<48> cost;
  static Problem p;
  const fw::Mat<6, 48> A = fw::Mat<6, 48>::Random();
  const fw::Vec<6> b = fw::Vec<6>::Random();
  const fw::Mat<12, 12> B = fw::Mat<12, 12>::Random();
  const fw::Vec<12> c = fw::Vec<12>::Random();
  test_support::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    cost.Reset(48);
    EXPECT_EQ(cost.Add("com", 2.0, A, b), fw::Status::kOk);
    EXPECT_EQ(cost.Add("contact", 0.5, B, c, 30), fw::Status::kOk);
    EXPECT_EQ(cost.Add("block", 0.5, A.block<6, 10>(0, 3), b, 3), fw::Status::kOk);
    EXPECT_EQ(cost.AddIdentity("reg", 1e-3, fw::Vec<48>::Zero()), fw::Status::kOk);
    EXPECT_EQ(cost.CopyTo(&p), fw::Status::kOk);
  }
  EXPECT_EQ(counter.allocations(), 0);
}

}  // namespace
