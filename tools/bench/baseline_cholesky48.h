// baseline_cholesky48.h: the project's reference benchmark workload (dense 48x48 Cholesky solve),
// shared by bench_baseline and any bench that wants the ratio from one run.
#pragma once

#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>

#include "firmware/core/types.h"

inline void BM_BaselineCholesky48(benchmark::State& state) {
  using M = fw::Mat<48, 48>;
  M a = M::Random();
  const M spd = a * a.transpose() + 48.0 * M::Identity();
  const fw::Vec<48> b = fw::Vec<48>::Random();
  for (auto _ : state) {
    Eigen::LLT<M> llt(spd);
    fw::Vec<48> x = llt.solve(b);
    benchmark::DoNotOptimize(x.data());
  }
}
