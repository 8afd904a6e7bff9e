// baseline_bench.cc: a fixed reference workload (dense 48x48 Cholesky solve) that every benchmark
// report can quote as a ratio, so figures from different machines or runs can be compared.
#include "tools/bench/baseline_cholesky48.h"

BENCHMARK(BM_BaselineCholesky48);

BENCHMARK_MAIN();
