// qpsolve_main.cc: `qpsolve FILE.qps [--cold|--warm] [--reg RHO] [--repeat N] [--kkt]`: solves a
// QPS file with the firmware QP solver and prints one line
//   status=... objective=... iterations=... time_us=...
// (--kkt appends the normalised KKT residuals). --cold (default) times a solve from scratch;
// --warm first solves once, then times a re-solve started from that solve's active set (the
// factorisation is recomputed, so only the active set is reused). time_us is the median over
// --repeat runs (default 21). Semi-definite G: when G is not positive definite the solve is
// repeated with proximal regularisation rho (--reg, default 1e-7 * max(1, max |G_jj|)).
// Exit status: 0 when the status is ok, 1 for another solver status, 2 for bad usage or files.

// The tool's capacity (256 variables) makes single matrices larger than Eigen's 128 KiB guard for
// fixed-size objects; they live in static storage here, never on the stack, so the guard is off
// in this translation unit only.
#define EIGEN_STACK_ALLOCATION_LIMIT 0

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "hal/status.h"
#include "firmware/qp/qp_solver.h"
#include "tools/qpsolve/qp_kkt.h"
#include "tools/qpsolve/qps_reader.h"
#include "tools/qpsolve/qps_to_problem.h"

namespace {

// The tool's capacity instantiation.
constexpr int kMaxN = 256, kMaxE = 256, kMaxI = 512;
using Problem = fw::qp::Problem<kMaxN, kMaxE, kMaxI>;
using Solver = fw::qp::Solver<kMaxN, kMaxE, kMaxI>;
using Result = fw::qp::Result<kMaxN, kMaxE, kMaxI>;
Problem g_problem;
Solver g_solver;
Result g_result;

int Usage() {
  std::fprintf(stderr, "usage: qpsolve FILE.qps [--cold|--warm] [--reg RHO] [--repeat N] [--kkt]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  bool warm = false, kkt = false;
  double reg = -1.0;
  int repeat = 21;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--cold") {
      warm = false;
    } else if (a == "--warm") {
      warm = true;
    } else if (a == "--kkt") {
      kkt = true;
    } else if (a == "--reg" && i + 1 < argc) {
      reg = std::atof(argv[++i]);
    } else if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (!a.empty() && a[0] == '-') {
      return Usage();
    } else if (path.empty()) {
      path = a;
    } else {
      return Usage();
    }
  }
  if (path.empty()) return Usage();
  qps::Model model;
  std::string error, warnings;
  if (!qps::ReadQps(path, &model, &error, &warnings)) {
    std::fprintf(stderr, "qpsolve: %s\n", error.c_str());
    return 2;
  }
  if (!warnings.empty()) std::fprintf(stderr, "%s", warnings.c_str());
  if (!qps::ToProblem(model, &g_problem, &error)) {
    std::fprintf(stderr, "qpsolve: %s: %s\n", path.c_str(), error.c_str());
    return 2;
  }

  fw::qp::Options options;
  // Decide the regularisation once: none when G is positive definite.
  fw::Status status = g_solver.Solve(g_problem, options, &g_result);
  if (status == fw::Status::kNotPositiveDefinite || reg > 0.0) {
    double max_diag = 1.0;
    for (int j = 0; j < g_problem.n; ++j) max_diag = std::max(max_diag, std::abs(g_problem.G(j, j)));
    options.regularization = reg > 0.0 ? reg : 1e-7 * max_diag;
  }
  std::vector<double> times;
  for (int k = 0; k < repeat; ++k) {
    g_solver.Reset();
    fw::qp::Options o = options;
    if (warm) {
      status = g_solver.Solve(g_problem, o, &g_result);  // sets the warm start set
      if (status != fw::Status::kOk) break;
      o.warm_start = true;
      o.reuse_factorization = false;
    }
    const auto t0 = std::chrono::steady_clock::now();
    status = g_solver.Solve(g_problem, o, &g_result);
    const auto t1 = std::chrono::steady_clock::now();
    times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  std::sort(times.begin(), times.end());
  const double median_us = times.empty() ? 0.0 : times[times.size() / 2];
  std::printf("status=%s objective=%.10g iterations=%d time_us=%.2f", fw::StatusName(status), g_result.objective,
              g_result.iterations, median_us);
  if (kkt) {
    const qp_kkt::Residuals r = qp_kkt::Compute(g_problem, g_result);
    std::printf(" stationarity=%.2e primal=%.2e dual=%.2e complementarity=%.2e", r.stationarity, r.primal, r.dual,
                r.complementarity);
  }
  std::printf("\n");
  return status == fw::Status::kOk ? 0 : 1;
}
