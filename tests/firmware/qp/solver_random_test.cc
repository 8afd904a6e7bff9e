// solver_random_test.cc: random problems with known optima (assorted sizes, condition numbers up
// to 1e8, degenerate and duplicated active rows, bounds): objective, solution and KKT residuals.
#include <gtest/gtest.h>

#include <cstdio>

#include "tests/firmware/qp/solver_sizes.h"
#include "tests/firmware/qp/qp_test_support.h"

namespace {

using fw::Status;

struct Stats {
  int solved = 0;
  double worst_kkt = 0.0;
  double worst_obj = 0.0;
  int max_iter = 0;
};

// Runs `count` problems in capacity <NV, NE, NI> with sizes drawn up to the capacity.
template <int NV, int NE, int NI>
Stats RunFamily(std::uint64_t seed, int count, double max_log_cond, bool bounds) {
  static fw::qp::Solver<NV, NE, NI> solver;
  static fw::qp::Problem<NV, NE, NI> problem;
  static fw::qp::Result<NV, NE, NI> result;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Stats st;
  for (int t = 0; t < count; ++t) {
    const int n = 1 + static_cast<int>(U(rng) * NV);
    const int me = std::min(NE, static_cast<int>(U(rng) * std::min(NE + 1, n)));
    const int mi = static_cast<int>(U(rng) * (NI + 1));
    const double cond = std::pow(10.0, U(rng) * max_log_cond);
    const bool degenerate = U(rng) < 0.5;
    const auto known = qp_test::MakeKnownProblem(rng, n, me, mi, cond, degenerate, bounds && U(rng) < 0.5, &problem);
    fw::qp::Options opt;
    const Status s = solver.Solve(problem, opt, &result);
    EXPECT_EQ(s, Status::kOk) << "problem " << t << " n=" << n << " me=" << me << " mi=" << mi
                              << " cond=" << cond << " degenerate=" << degenerate;
    if (s != Status::kOk) continue;
    const qp_test::Kkt k = qp_test::ComputeKkt(problem, result);
    const double obj_err = std::abs(result.objective - known.objective) / std::max(1.0, std::abs(known.objective));
    EXPECT_LT(k.Max(), 1e-8) << "problem " << t << " n=" << n << " me=" << me << " mi=" << mi << " cond=" << cond
                             << " stat=" << k.stationarity << " prim=" << k.primal << " dual=" << k.dual
                             << " compl=" << k.complementarity;
    EXPECT_LT(obj_err, 1e-8) << "problem " << t << " n=" << n << " me=" << me << " mi=" << mi << " cond=" << cond;
    st.solved++;
    st.worst_kkt = std::max(st.worst_kkt, k.Max());
    st.worst_obj = std::max(st.worst_obj, obj_err);
    st.max_iter = std::max(st.max_iter, result.iterations);
  }
  std::printf("family <%d,%d,%d>: %d solved, worst KKT %.2e, worst objective error %.2e, max iterations %d\n", NV,
              NE, NI, st.solved, st.worst_kkt, st.worst_obj, st.max_iter);
  return st;
}

TEST(QpSolverRandom, SmallProblemsMatchKnownOptimum) { RunFamily<6, 3, 12>(1, 600, 8.0, true); }
TEST(QpSolverRandom, MediumProblemsMatchKnownOptimum) { RunFamily<24, 10, 48>(2, 400, 8.0, true); }
TEST(QpSolverRandom, IdSizedProblemsMatchKnownOptimum) { RunFamily<48, 6, 90>(3, 200, 8.0, true); }
TEST(QpSolverRandom, TsidSizedProblemsMatchKnownOptimum) { RunFamily<60, 36, 40>(4, 150, 8.0, false); }
TEST(QpSolverRandom, FlywheelSizedBoundsOnly) { RunFamily<120, 1, 1>(5, 40, 6.0, true); }

}  // namespace
