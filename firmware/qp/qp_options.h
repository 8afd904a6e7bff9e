// qp_options.h: per-call settings of the QP solver (iteration cap, warm start, tolerances).
#pragma once

namespace fw::qp {

struct Options {
  // Hard cap on active-set changes (each constraint added or dropped counts one) in one Solve,
  // summed over proximal rounds. Reaching it returns Status::kIterationLimit with the fallback.
  int max_iterations = 1000;

  // Start from the remembered active set (the one of the last optimal Solve of this solver, or
  // the one given to Solver::SetWarmStart). Constraints of it that no longer exist, became
  // linearly dependent or carry a negative multiplier are dropped; the result is the same
  // optimum as a cold start, usually in fewer iterations.
  bool warm_start = false;

  // Reuse the factorisation of the previous Solve when G (and, for the equality stage, CE) are
  // bitwise identical to it. Never changes the answer, only skips work.
  bool reuse_factorization = true;

  // A constraint counts as violated when its residual, divided by the norm of its row, is below
  // -feasibility_tolerance * (1 + |x|_inf). Dimension: that of x.
  double feasibility_tolerance = 1e-11;

  // Proximal regularisation rho >= 0 for positive semi-definite G: when rho > 0 the solver
  // iterates x_{k+1} = argmin f(x) + rho/2 |x - x_k|^2 over the constraints (warm-started, one
  // factorisation of G + rho I) until |x_{k+1} - x_k|_inf <= proximal_tolerance * (1 + |x|_inf),
  // at most max_proximal_rounds times (kIterationLimit beyond). rho = 0 solves the QP directly
  // and needs G positive definite.
  double regularization = 0.0;
  double proximal_tolerance = 1e-13;
  int max_proximal_rounds = 200;
};

}  // namespace fw::qp
