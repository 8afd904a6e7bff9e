// ddp_config.h: iteration cap, tolerances, regularisation and line-search settings of the DDP.
#pragma once

#include <array>

#include "hal/status.h"

namespace fw::planner {

inline constexpr int kMaxDdpIterations = 50;  // hard cap on DdpConfig::max_iterations

struct DdpConfig {
  int max_iterations = 30;  // forward passes; 1..kMaxDdpIterations (kIterationLimit when hit)
  // Termination (thesis 2.2): stop when the cost-to-go at X0 changes by no more than
  // abs_tolerance + rel_tolerance * cost between accepted iterations, or when the backward
  // pass predicts no more than that decrease.
  double rel_tolerance = 1e-7;
  double abs_tolerance = 1e-10;
  int max_line_search_steps = 12;  // step halvings per iteration (alpha = 1, 1/2, ...)
  double armijo_fraction = 1e-4;   // accept when the decrease >= this x the predicted one
  // Levenberg-Marquardt regularisation of Q_uu: starts at 0 (pure DDP), raised by mu_factor
  // on a non-positive-definite Q_uu or a failed line search, lowered after a success.
  double mu_min = 1e-9;
  double mu_max = 1e8;
  double mu_factor = 10.0;  // >= 2 (checked)
};

struct DdpReport {
  Status status = Status::kNotReady;
  Status lqr_status = Status::kNotReady;  // terminal LQR (initialisation) result
  int iterations = 0;                     // forward passes tried
  int history_size = 0;                   // entries of cost_history in use
  // cost_history[0]: cost of the LQR-policy rollout; then the cost after each accepted pass.
  std::array<double, kMaxDdpIterations + 1> cost_history{};
  double final_mu = 0.0;
  int regularisation_increases = 0;
  int rejected_line_searches = 0;
};

}  // namespace fw::planner
