// baseline_bench.cc: a fixed reference workload (dense 48x48 Cholesky solve) that every benchmark
// report can quote as a ratio, so figures from different machines or runs can be compared.
#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>

#include "firmware/core/types.h"

namespace {

void BM_BaselineCholesky48(benchmark::State& state) {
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
BENCHMARK(BM_BaselineCholesky48);

}  // namespace

BENCHMARK_MAIN();
