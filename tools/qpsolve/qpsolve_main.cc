// qpsolve_main.cc: `qpsolve FILE.qps [--cold|--warm] [--reg RHO] [--repeat N] [--kkt]`: solves a
// QPS file with the firmware QP solver and prints one line
//   status=... objective=... iterations=... time_us=...
// (--kkt appends the normalised KKT residuals). --cold (default) times a solve from scratch;
// --warm first solves once, then times a re-solve started from that solve's active set (the
// factorisation is recomputed, so only the active set is reused). time_us is the median over
// --repeat runs (default 21). Semi-definite G: when G is not positive definite the solve is
// repeated with proximal regularisation rho (--reg, default 1e-7 * max(1, max |G_jj|)).
// The solver needs a convex problem: an indefinite G (smallest eigenvalue below -1e-10 x the
// largest) gives status=not_convex before any solve, with or without --reg (regularisation hid
// the negative curvature and reported a saddle point as ok). When the regularised path of a
// semi-definite G ends at its iteration limit, the problem is solved again with every variable
// boxed to +-1e6 and +-1e8 (times the largest finite bound): a solution on the box whose
// objective keeps falling is reported as status=unbounded objective=-inf.
// Exit status: 0 when the status is ok, 1 for another solver status, 2 for bad usage or files.

// The tool's capacity (256 variables) makes single matrices larger than Eigen's 128 KiB guard for
// fixed-size objects; they live in static storage here, never on the stack, so the guard is off
// in this translation unit only.
#define EIGEN_STACK_ALLOCATION_LIMIT 0

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "hal/status.h"
#include "firmware/qp/qp_solver.h"
#include "tools/cli/cli_options.h"
#include "tools/qpsolve/qp_convexity.h"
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
Problem g_boxed;
Solver g_solver;
Result g_result;

// Solves g_problem with every variable boxed to +-box; true with *objective when that is ok.
bool SolveBoxed(double box, const fw::qp::Options& options, double* objective, int* on_box) {
  qp_convexity::BoxVariables(g_problem, box, &g_boxed);
  g_solver.Reset();
  if (g_solver.Solve(g_boxed, options, &g_result) != fw::Status::kOk) return false;
  *objective = g_result.objective;
  *on_box = qp_convexity::OnTheBox(g_problem, g_result.x, box);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  bool cold = false, warm = false, kkt = false;
  double reg = -1.0;
  int repeat = 21;
  CLI::App app{"Solves a QP in QPS format (free MPS with QUADOBJ) with the firmware QP solver and prints one line "
               "status=... objective=... iterations=... time_us=...",
               "qpsolve"};
  app.add_option("file", path, "the QPS file")->required();
  auto* cold_opt = app.add_flag("--cold", cold, "time a solve from scratch (default)");
  app.add_flag("--warm", warm, "time a re-solve from the first solve's active set")->excludes(cold_opt);
  app.add_option("--reg", reg, "proximal regularisation rho for a semi-definite Q (default 1e-7 * max(1, max |Q_jj|))")
      ->check(tools_cli::Real(1e-300, 1e10));
  app.add_option("--repeat", repeat, "timed runs; time_us is their median")->check(tools_cli::Integer(1, 100000));
  app.add_flag("--kkt", kkt, "append the normalised KKT residuals");
  app.footer("Exit status: 0 status=ok, 1 another status (not_convex, unbounded, infeasible, ...), 2 bad usage or files.");
  if (const int rc = tools_cli::Parse(app, argc, argv); rc >= 0) return rc;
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

  // The solver finds minima of convex problems only.
  const qp_convexity::Curvature curvature = qp_convexity::HessianCurvature(g_problem);
  if (curvature.Indefinite()) {
    std::fprintf(stderr,
                 "qpsolve: %s: Q is indefinite (smallest eigenvalue %.3g, mostly along %s; largest %.3g): the problem is "
                 "not convex, and its stationary points need not be minima\n",
                 path.c_str(), curvature.min_eigenvalue, model.columns[static_cast<std::size_t>(curvature.min_direction_variable)].c_str(),
                 curvature.max_eigenvalue);
    std::printf("status=not_convex objective=nan iterations=0 time_us=0.00\n");
    return 1;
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
  if (status == fw::Status::kIterationLimit && options.regularization > 0.0) {
    // A semi-definite Q: is the objective unbounded below along a zero-curvature direction?
    double scale = 1.0;
    for (int j = 0; j < g_problem.n; ++j) {
      for (double b : {g_problem.lower[j], g_problem.upper[j]}) {
        if (std::isfinite(b)) scale = std::max(scale, std::abs(b));
      }
    }
    double f1 = 0.0, f2 = 0.0;
    int j1 = -1, j2 = -1;
    if (SolveBoxed(1e6 * scale, options, &f1, &j1) && SolveBoxed(1e8 * scale, options, &f2, &j2) && j1 >= 0 &&
        j2 >= 0 && f2 < f1 - 1e-9 * std::abs(f1)) {
      std::fprintf(stderr,
                   "qpsolve: %s: the objective has no lower bound: boxed to +-%.3g it reaches %.6g, to +-%.3g %.6g, "
                   "with %s on the box\n",
                   path.c_str(), 1e6 * scale, f1, 1e8 * scale, f2, model.columns[static_cast<std::size_t>(j2)].c_str());
      std::printf("status=unbounded objective=-inf iterations=%d time_us=%.2f\n", g_result.iterations, median_us);
      return 1;
    }
  }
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
