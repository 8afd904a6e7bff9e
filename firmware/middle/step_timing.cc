// step_timing.cc: grid + golden-section search over the touchdown time, placement QP inside.
#include "firmware/middle/step_timing.h"

#include <algorithm>
#include <cmath>

namespace fw::middle {

TimingBounds StepTimingBounds(double t_prev_s, double window_s, double cap_s) {
  TimingBounds b;
  b.min_s = std::max(t_prev_s - window_s, 0.0);
  b.max_s = std::min(t_prev_s + window_s, cap_s);
  if (b.max_s < b.min_s) b.max_s = b.min_s;
  return b;
}

Status StepTimingOptimizer::EvaluateAt(const StepTimingInput& in, double t_s,
                                       FootPlacementOutput& out) {
  scratch_ = in.placement;
  scratch_.time_to_touchdown_s = t_s;
  if (in.optimise_placement) return qp_.Solve(scratch_, out);
  const Vec2 p = ProjectIntoRegion(in.placement.region, in.placement.stance_xy_m,
                                   in.placement.stance_yaw_rad, in.placement.stance_side,
                                   in.placement.planned_xy_m);
  return qp_.Evaluate(scratch_, p, out);
}

Status StepTimingOptimizer::Solve(const StepTimingInput& in, StepTimingOutput& out) {
  out = StepTimingOutput{};
  const TimingBounds& b = in.bounds;
  const bool bounds_ok = std::isfinite(b.min_s) && std::isfinite(b.max_s) && b.min_s >= 0.0 &&
                         b.max_s >= b.min_s;
  if (!bounds_ok || !FootPlacementInputValid(in.placement)) {
    double t = in.placement.time_to_touchdown_s;
    if (!std::isfinite(t) || t < 0.0) t = 0.0;
    if (bounds_ok) t = std::clamp(t, b.min_s, b.max_s);
    out.time_to_touchdown_s = t;
    IgnoreStatus(qp_.Solve(in.placement, out.placement),
                 "the input is invalid: Solve fills the safe foothold");
    return Status::kInvalidInput;
  }
  if (!in.optimise_timing) {
    out.time_to_touchdown_s = in.placement.time_to_touchdown_s;
    out.evaluations = 1;
    return EvaluateAt(in, out.time_to_touchdown_s, out.placement);
  }
  double best_t = b.min_s;
  double best_cost = INFINITY;
  Status best_status = Status::kNumericalFailure;
  FootPlacementOutput trial;
  // Keeps the lowest-cost successful evaluation (or, while none succeeded, the last failure).
  auto consider = [&](double t) -> double {
    const Status st = EvaluateAt(in, t, trial);
    ++out.evaluations;
    if (st != Status::kOk) {
      if (best_status != Status::kOk) {
        best_status = st;
        best_t = t;
        out.placement = trial;
      }
      return INFINITY;
    }
    if (best_status != Status::kOk || trial.cost < best_cost) {
      best_cost = trial.cost;
      best_t = t;
      best_status = Status::kOk;
      out.placement = trial;
    }
    return trial.cost;
  };
  if (b.max_s - b.min_s <= 0.0) {
    consider(b.min_s);
  } else {
    // Coarse grid.
    const double h = (b.max_s - b.min_s) / (kTimingGridPoints - 1);
    int best_i = 0;
    double best_grid = INFINITY;
    for (int i = 0; i < kTimingGridPoints; ++i) {
      const double c = consider(b.min_s + h * i);
      if (c < best_grid) {
        best_grid = c;
        best_i = i;
      }
    }
    // Golden-section refinement on the neighbouring grid cells.
    double lo = b.min_s + h * std::max(best_i - 1, 0);
    double hi = b.min_s + h * std::min(best_i + 1, kTimingGridPoints - 1);
    constexpr double kInvPhi = 0.6180339887498949;  // (sqrt(5) - 1) / 2
    double c1 = hi - kInvPhi * (hi - lo);
    double c2 = lo + kInvPhi * (hi - lo);
    double f1 = consider(c1);
    double f2 = consider(c2);
    for (int it = 0; it < kTimingGoldenIterations; ++it) {
      if (f1 <= f2) {
        hi = c2;
        c2 = c1;
        f2 = f1;
        c1 = hi - kInvPhi * (hi - lo);
        f1 = consider(c1);
      } else {
        lo = c1;
        c1 = c2;
        f1 = f2;
        c2 = lo + kInvPhi * (hi - lo);
        f2 = consider(c2);
      }
    }
  }
  out.time_to_touchdown_s = best_t;
  return best_status;
}

}  // namespace fw::middle
