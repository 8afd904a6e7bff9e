// qp_bench.cc: QP solver timing on the issue-4 families, cold, warm and hot, with median / worst
// time and iteration counters. `bench_qp --qps_out=DIR` also writes the problems as QPS files.
//
//   (a) whole-body ID shape 48/6/90 (random stand-in), (b) TSID size 60/36/40.
//   Cold: 100 fixed-seed problems, each solved from scratch (no warm start, no reuse).
//   Warm: 100 consecutive ticks of one problem whose every coefficient changes by 1e-3 a tick;
//         the active set of the previous tick is the start (factorisation recomputed).
//   Hot:  the same, but only g, ce, ci change (G, CE, CI fixed), so the factorisation is reused.
// Counters: median_us / worst_us (per solve, steady_clock around Solve, over all benchmark
// iterations), cpu_median_us / cpu_worst_us (the same with the thread's CPU clock, which leaves
// out time the thread was preempted on a shared machine), iters_median / iters_worst.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <string>
#include <vector>

#include <time.h>

#include "firmware/qp/qp_solver.h"
#include "tools/bench/baseline_cholesky48.h"
#include "tools/qp_bench/qp_families.h"

namespace {

constexpr int kPool = 100;

template <int NV, int NE, int NI>
struct Family {
  std::vector<fw::qp::Problem<NV, NE, NI>> cold;   // independent problems
  std::vector<fw::qp::Problem<NV, NE, NI>> warm;   // consecutive ticks, all data changing
  std::vector<fw::qp::Problem<NV, NE, NI>> hot;    // consecutive ticks, vectors changing
  explicit Family(std::uint64_t seed) : cold(kPool), warm(kPool), hot(kPool) {
    for (int k = 0; k < kPool; ++k) qp_bench::MakeFamilyProblem(seed + 1000 + k, &cold[k]);
    std::mt19937_64 rng(seed);
    qp_bench::MakeFamilyProblem(seed, &warm[0]);
    hot[0] = warm[0];
    for (int k = 1; k < kPool; ++k) {
      warm[k] = warm[k - 1];
      qp_bench::NextTick(rng, 1e-3, true, &warm[k]);
      hot[k] = hot[k - 1];
      qp_bench::NextTick(rng, 1e-3, false, &hot[k]);
    }
  }
};

template <int NV, int NE, int NI>
Family<NV, NE, NI>& GetFamily(std::uint64_t seed) {
  static Family<NV, NE, NI> f(seed);
  return f;
}

enum Mode { kCold = 0, kWarm = 1, kHot = 2 };

double ThreadCpuUs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e6 * static_cast<double>(t.tv_sec) + 1e-3 * static_cast<double>(t.tv_nsec);
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

template <int NV, int NE, int NI>
void BM_Qp(benchmark::State& state, std::uint64_t seed, Mode mode) {
  static fw::qp::Solver<NV, NE, NI> solver;
  static fw::qp::Result<NV, NE, NI> result;
  Family<NV, NE, NI>& fam = GetFamily<NV, NE, NI>(seed);
  const auto& pool = mode == kCold ? fam.cold : (mode == kWarm ? fam.warm : fam.hot);
  fw::qp::Options o;
  o.warm_start = mode != kCold;
  o.reuse_factorization = mode == kHot;
  std::vector<double> us, cpu, iters;
  us.reserve(1 << 16);
  cpu.reserve(1 << 16);
  iters.reserve(1 << 16);
  int k = 0;
  int failures = 0;
  solver.Reset();
  for (auto _ : state) {
    if (k == 0 && mode != kCold) {  // the sequence restarts: the first tick starts cold
      solver.Reset();
    }
    const double c0 = ThreadCpuUs();
    const auto t0 = std::chrono::steady_clock::now();
    const fw::Status s = solver.Solve(pool[k], o, &result);
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = ThreadCpuUs();
    benchmark::DoNotOptimize(result.x.data());
    if (s != fw::Status::kOk) ++failures;
    if (k > 0 || mode == kCold) {
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      cpu.push_back(c1 - c0);
      iters.push_back(result.iterations);
    }
    k = (k + 1) % kPool;
  }
  state.counters["median_us"] = Median(us);
  state.counters["worst_us"] = us.empty() ? 0.0 : *std::max_element(us.begin(), us.end());
  state.counters["cpu_median_us"] = Median(cpu);
  state.counters["cpu_worst_us"] = cpu.empty() ? 0.0 : *std::max_element(cpu.begin(), cpu.end());
  state.counters["iters_median"] = Median(iters);
  state.counters["iters_worst"] = iters.empty() ? 0.0 : *std::max_element(iters.begin(), iters.end());
  state.counters["failures"] = failures;
}

constexpr std::uint64_t kSeedA = 48690, kSeedB = 603640;

void BM_QpIdShape48x6x90_Cold(benchmark::State& s) { BM_Qp<48, 6, 90>(s, kSeedA, kCold); }
void BM_QpIdShape48x6x90_Warm(benchmark::State& s) { BM_Qp<48, 6, 90>(s, kSeedA, kWarm); }
void BM_QpIdShape48x6x90_Hot(benchmark::State& s) { BM_Qp<48, 6, 90>(s, kSeedA, kHot); }
void BM_QpTsid60x36x40_Cold(benchmark::State& s) { BM_Qp<60, 36, 40>(s, kSeedB, kCold); }
void BM_QpTsid60x36x40_Warm(benchmark::State& s) { BM_Qp<60, 36, 40>(s, kSeedB, kWarm); }
void BM_QpTsid60x36x40_Hot(benchmark::State& s) { BM_Qp<60, 36, 40>(s, kSeedB, kHot); }
BENCHMARK(BM_QpIdShape48x6x90_Cold);
BENCHMARK(BM_QpIdShape48x6x90_Warm);
BENCHMARK(BM_QpIdShape48x6x90_Hot);
BENCHMARK(BM_QpTsid60x36x40_Cold);
BENCHMARK(BM_QpTsid60x36x40_Warm);
BENCHMARK(BM_QpTsid60x36x40_Hot);

// The project's reference workload, so the ratio can be read from one run.
BENCHMARK(BM_BaselineCholesky48);

bool WriteAll(const std::string& dir) {
  auto& a = GetFamily<48, 6, 90>(kSeedA);
  auto& b = GetFamily<60, 36, 40>(kSeedB);
  char name[64];
  for (int k = 0; k < kPool; ++k) {
    std::snprintf(name, sizeof(name), "ID48_%03d", k);
    if (!qp_bench::WriteQps(dir + "/" + name + ".qps", name, a.cold[k])) return false;
    std::snprintf(name, sizeof(name), "TSID60_%03d", k);
    if (!qp_bench::WriteQps(dir + "/" + name + ".qps", name, b.cold[k])) return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--qps_out=", 10) == 0) {
      const std::string dir = argv[i] + 10;
      if (!WriteAll(dir)) {
        std::fprintf(stderr, "bench_qp: cannot write QPS files into %s\n", dir.c_str());
        return 2;
      }
      std::printf("wrote %d QPS files per family into %s\n", kPool, dir.c_str());
      return 0;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
