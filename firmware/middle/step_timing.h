// step_timing.h: touchdown time and foot placement optimised together (thesis 6.1.1, Eq. 6.1),
// by a bounded 1-D search over the time with the foot placement QP inside.
#pragma once

#include "hal/status.h"
#include "firmware/middle/foot_placement_qp.h"

namespace fw::middle {

// Fixed evaluation budget of the time search: a uniform grid over [t_min, t_max], then
// golden-section refinement around the best grid point. Each evaluation is one foot placement
// QP (or one cost evaluation when the placement is fixed).
inline constexpr int kTimingGridPoints = 9;
inline constexpr int kTimingGoldenIterations = 14;
inline constexpr int kTimingMaxEvaluations = kTimingGridPoints + 2 + kTimingGoldenIterations;

// The 6.1.1 bounds on the time to touchdown from the previous optimum t_prev (0.5 s, the nominal
// cycle, at the start of a swing): [max(t_prev - window, 0), min(t_prev + window, cap)].
struct TimingBounds {
  double min_s = 0.0;
  double max_s = 0.0;
};
TimingBounds StepTimingBounds(double t_prev_s, double window_s = 0.05, double cap_s = 2.0);

struct StepTimingInput {
  FootPlacementInput placement;  // placement.time_to_touchdown_s: used only without timing
  TimingBounds bounds{};
  bool optimise_timing = true;     // false: t = placement.time_to_touchdown_s (Ch. 5 fixed timing)
  bool optimise_placement = true;  // false: p = p* projected into the region (timing only)
};

struct StepTimingOutput {
  double time_to_touchdown_s = 0.0;
  FootPlacementOutput placement;   // p, cost and predicted states at the chosen time
  int evaluations = 0;             // <= kTimingMaxEvaluations
};

// min_{t, p} sum_i (f(X_TD(t), T_i, p) - X*_{T_i})' V_{T_i} (...) + w |p - p*|^2, t in bounds,
// p in the stepping region (Eq. 6.1). X and Y share one touchdown time (the thesis treats the
// axes separately and notes they must be coupled by timing on a robot; with one axis at rest
// the coupled problem reduces to the thesis' one). The time search is not a proof of global
// optimality over t: it is the best of the grid and the refinement (cost non-convex in t).
// Statuses: kOk; kInvalidInput (inputs as for FootPlacementQp, bounds non-finite, reversed or
// negative); a QP status of the best evaluation. Safe output: t = clamped nominal time, p* in
// the region.
class StepTimingOptimizer {
 public:
  Status Solve(const StepTimingInput& in, StepTimingOutput& out);

 private:
  Status EvaluateAt(const StepTimingInput& in, double t_s, FootPlacementOutput& out);
  FootPlacementQp qp_;
  FootPlacementInput scratch_{};
};

}  // namespace fw::middle
