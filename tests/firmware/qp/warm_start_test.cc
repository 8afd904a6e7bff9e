// warm_start_test.cc: warm start on slowly changing problem sequences gives the cold solution in
// fewer iterations; factorisation reuse changes nothing but the work.
#include <gtest/gtest.h>

#include <cstdio>

#include "tests/firmware/qp/solver_sizes.h"
#include "tests/firmware/qp/qp_test_support.h"

namespace {

using fw::Status;
using fw::qp::Options;

// Perturbs every coefficient (all_data) or only the vectors g, ce, ci by relative noise eps.
template <int NV, int NE, int NI>
void Perturb(std::mt19937_64& rng, double eps, bool all_data, fw::qp::Problem<NV, NE, NI>* p) {
  std::normal_distribution<double> N(0.0, 1.0);
  const int n = p->n;
  p->g.head(n) += eps * (1.0 + p->g.head(n).cwiseAbs().maxCoeff()) * Eigen::VectorXd::NullaryExpr(n, [&] { return N(rng); });
  for (int i = 0; i < p->me; ++i) p->ce[i] += eps * (1.0 + std::abs(p->ce[i])) * N(rng);
  for (int i = 0; i < p->mi; ++i) p->ci[i] += eps * (1.0 + std::abs(p->ci[i])) * N(rng);
  if (!all_data) return;
  Eigen::MatrixXd E(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) E(i, j) = N(rng);
  const double gs = p->G.topLeftCorner(n, n).diagonal().minCoeff();
  p->G.topLeftCorner(n, n) += eps * gs * (E * E.transpose()) / n;  // stays positive definite
  for (int i = 0; i < p->me; ++i)
    for (int j = 0; j < n; ++j) p->CE(i, j) += eps * N(rng);
  for (int i = 0; i < p->mi; ++i)
    for (int j = 0; j < n; ++j) p->CI(i, j) += eps * N(rng);
}

template <int NV, int NE, int NI>
void RunSequence(std::uint64_t seed, int n, int me, int mi, bool all_data) {
  static fw::qp::Solver<NV, NE, NI> cold, warm;
  static fw::qp::Problem<NV, NE, NI> p;
  fw::qp::Result<NV, NE, NI> rc, rw;
  std::mt19937_64 rng(seed);
  qp_test::MakeKnownProblem(rng, n, me, mi, 1e4, false, true, &p);
  Options cold_opt;
  cold_opt.reuse_factorization = false;
  Options warm_opt;
  warm_opt.warm_start = true;
  int cold_iters = 0, warm_iters = 0;
  for (int tick = 0; tick < 100; ++tick) {
    ASSERT_EQ(cold.Solve(p, cold_opt, &rc), Status::kOk) << tick;
    ASSERT_EQ(warm.Solve(p, warm_opt, &rw), Status::kOk) << tick;
    const double scale = 1.0 + rc.x.cwiseAbs().maxCoeff();
    EXPECT_LT((rc.x - rw.x).cwiseAbs().maxCoeff() / scale, 1e-9) << tick;
    EXPECT_NEAR(rc.objective, rw.objective, 1e-10 * (1.0 + std::abs(rc.objective))) << tick;
    EXPECT_LT(qp_test::ComputeKkt(p, rw).Max(), 1e-9) << tick;
    if (tick > 0) {  // the first warm solve has nothing to start from
      cold_iters += rc.iterations;
      warm_iters += rw.iterations;
    }
    Perturb(rng, 1e-3, all_data, &p);
  }
  std::printf("<%d,%d,%d> %s: iterations over 99 ticks cold %d, warm %d\n", n, me, mi,
              all_data ? "all data change" : "vectors change", cold_iters, warm_iters);
  EXPECT_LT(warm_iters, cold_iters / 2);
}

TEST(QpWarmStart, IdShapeAllDataChanging) { RunSequence<48, 6, 90>(11, 48, 6, 90, true); }
TEST(QpWarmStart, IdShapeVectorsChanging) { RunSequence<48, 6, 90>(12, 48, 6, 90, false); }
TEST(QpWarmStart, TsidShapeAllDataChanging) { RunSequence<60, 36, 40>(13, 60, 36, 40, true); }
TEST(QpWarmStart, SmallShapeVectorsChanging) { RunSequence<24, 10, 48>(14, 10, 2, 20, false); }

TEST(QpWarmStart, FactorisationReuseIsBitIdentical) {
  static fw::qp::Solver<48, 6, 90> fresh, reusing;
  static fw::qp::Problem<48, 6, 90> p;
  fw::qp::Result<48, 6, 90> a, b;
  std::mt19937_64 rng(21);
  qp_test::MakeKnownProblem(rng, 48, 6, 90, 1e6, true, true, &p);
  Options no_reuse;
  no_reuse.reuse_factorization = false;
  for (int tick = 0; tick < 20; ++tick) {
    fresh.Reset();
    ASSERT_EQ(fresh.Solve(p, no_reuse, &a), Status::kOk);
    ASSERT_EQ(reusing.Solve(p, Options{}, &b), Status::kOk);
    EXPECT_EQ(Eigen::VectorXd(a.x), Eigen::VectorXd(b.x)) << tick;
    EXPECT_EQ(a.objective, b.objective);
    Perturb(rng, 1e-3, tick % 5 == 4, &p);  // G, CE change every fifth tick only
  }
}

TEST(QpWarmStart, StaleWarmSetIsRepairedAndExplicitSetIsUsed) {
  static fw::qp::Solver<24, 10, 48> s, cold;  // capacity above the sizes in use (20, 2, 40)
  static fw::qp::Problem<24, 10, 48> p;
  fw::qp::Result<24, 10, 48> r, rc;
  std::mt19937_64 rng(31);
  qp_test::MakeKnownProblem(rng, 20, 2, 40, 1e3, false, true, &p);
  ASSERT_EQ(cold.Solve(p, Options{}, &rc), Status::kOk);
  // A wrong guess: every inequality and bound, plus indices that do not exist.
  fw::qp::ActiveSet<24> guess;
  for (int i = 0; i < 20 && !guess.full(); ++i) {
    (void)guess.PushBack({fw::qp::ConstraintKind::kInequality, static_cast<std::int16_t>(i)});
  }
  guess[0].index = 39 + 100;  // out of range: ignored
  s.SetWarmStart(guess);
  Options o;
  o.warm_start = true;
  ASSERT_EQ(s.Solve(p, o, &r), Status::kOk);
  EXPECT_LT((r.x - rc.x).norm() / (1 + rc.x.norm()), 1e-10);
  // The exact active set: the solve makes no change at all.
  s.SetWarmStart(rc.active);
  ASSERT_EQ(s.Solve(p, o, &r), Status::kOk);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_LT((r.x - rc.x).norm() / (1 + rc.x.norm()), 1e-10);
}

}  // namespace

namespace {

// A hot start (bitwise equal G, CE) must notice when a row of its active set changed.
TEST(QpWarmStart, HotStartNoticesChangedActiveRow) {
  static fw::qp::Solver<30, 3, 60> hot, cold;
  static fw::qp::Problem<30, 3, 60> p;
  fw::qp::Result<30, 3, 60> rh, rc;
  std::mt19937_64 rng(51);
  qp_test::MakeKnownProblem(rng, 30, 3, 60, 1e4, false, true, &p);
  Options o;
  o.warm_start = true;
  ASSERT_EQ(hot.Solve(p, o, &rh), Status::kOk);
  int changed = 0;
  for (const auto& c : rh.active) {
    if (c.kind != fw::qp::ConstraintKind::kInequality) continue;
    p.CI.row(c.index).head(30) *= 1.01;  // same constraint scaled... and tilted:
    p.CI(c.index, 0) += 0.05;
    if (++changed == 3) break;
  }
  ASSERT_EQ(changed, 3);
  ASSERT_EQ(hot.Solve(p, o, &rh), Status::kOk);
  ASSERT_EQ(cold.Solve(p, Options{}, &rc), Status::kOk);
  EXPECT_LT((rh.x - rc.x).cwiseAbs().maxCoeff() / (1 + rc.x.cwiseAbs().maxCoeff()), 1e-10);
  EXPECT_LT(qp_test::ComputeKkt(p, rh).Max(), 1e-9);
}

}  // namespace
