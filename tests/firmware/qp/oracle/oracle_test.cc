// oracle_test.cc: >= 2000 random QPs (condition numbers up to 1e8, redundant equalities,
// duplicated and parallel inequality rows, bounds, fixed variables) against cvxopt optima
// certified by make_oracle.py: objective within 1e-8 relative, KKT residuals below 1e-8.
// Host only: the data file is made by /usr/bin/python3 with Debian's python3-cvxopt.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "firmware/qp/qp_solver.h"
#include "tools/qpsolve/qp_kkt.h"

namespace {

struct Reader {
  std::ifstream in;
  template <typename T>
  T Get() {
    T v{};
    in.read(reinterpret_cast<char*>(&v), sizeof(T));
    return v;
  }
};

struct Tally {
  int solved = 0, checked = 0;
  double worst_obj = 0.0, worst_kkt = 0.0;
};

template <int NV, int NE, int NI>
void SolveOne(Reader& r, int n, int me, int mi, int index, Tally* tally) {
  static fw::qp::Problem<NV, NE, NI> p;
  static fw::qp::Solver<NV, NE, NI> solver;
  static fw::qp::Result<NV, NE, NI> result;
  p.Clear(n, me, mi);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) p.G(i, j) = r.Get<double>();
  for (int j = 0; j < n; ++j) p.g[j] = r.Get<double>();
  for (int i = 0; i < me; ++i)
    for (int j = 0; j < n; ++j) p.CE(i, j) = r.Get<double>();
  for (int i = 0; i < me; ++i) p.ce[i] = r.Get<double>();
  for (int i = 0; i < mi; ++i)
    for (int j = 0; j < n; ++j) p.CI(i, j) = r.Get<double>();
  for (int i = 0; i < mi; ++i) p.ci[i] = r.Get<double>();
  for (int j = 0; j < n; ++j) p.lower[j] = r.Get<double>();
  for (int j = 0; j < n; ++j) p.upper[j] = r.Get<double>();
  const double oracle = r.Get<double>();
  fw::qp::Options o;
  o.warm_start = index % 2 == 1;  // a warm start from an unrelated problem must not matter
  const fw::Status s = solver.Solve(p, o, &result);
  ++tally->checked;
  ASSERT_EQ(s, fw::Status::kOk) << "problem " << index << " n=" << n << " me=" << me << " mi=" << mi;
  const double err = std::abs(result.objective - oracle) / std::max(1.0, std::abs(oracle));
  const qp_kkt::Residuals k = qp_kkt::Compute(p, result);
  EXPECT_LT(err, 1e-8) << "problem " << index << " n=" << n << " me=" << me << " mi=" << mi << " ours "
                       << result.objective << " cvxopt " << oracle;
  EXPECT_LT(k.Max(), 1e-8) << "problem " << index << " stat=" << k.stationarity << " prim=" << k.primal
                           << " dual=" << k.dual << " compl=" << k.complementarity;
  ++tally->solved;
  tally->worst_obj = std::max(tally->worst_obj, err);
  tally->worst_kkt = std::max(tally->worst_kkt, k.Max());
}

TEST(QpOracle, RandomProblemsMatchCvxopt) {
  const char* env = std::getenv("QP_ORACLE_FILE");
  const std::string path = env ? env : "build/host/qp_oracle/random_qps.bin";
  Reader r;
  r.in.open(path, std::ios::binary);
  ASSERT_TRUE(r.in) << "missing " << path << " (made by tests/firmware/qp/oracle/make_oracle.py)";
  const int count = r.Get<std::int32_t>();
  ASSERT_GE(count, 2000);
  Tally tally;
  for (int t = 0; t < count; ++t) {
    const int n = r.Get<std::int32_t>(), me = r.Get<std::int32_t>(), mi = r.Get<std::int32_t>();
    (void)r.Get<std::int32_t>();  // flag
    ASSERT_TRUE(r.in) << "truncated at problem " << t;
    if (n <= 8 && me <= 4 && mi <= 16) {
      SolveOne<8, 4, 16>(r, n, me, mi, t, &tally);
    } else {
      ASSERT_LE(n, 64);
      ASSERT_LE(me, 40);
      ASSERT_LE(mi, 120);
      SolveOne<64, 40, 120>(r, n, me, mi, t, &tally);
    }
  }
  std::printf("%d problems: %d solved, worst objective error %.2e, worst KKT %.2e\n", tally.checked, tally.solved,
              tally.worst_obj, tally.worst_kkt);
  EXPECT_EQ(tally.solved, count);
}

}  // namespace
