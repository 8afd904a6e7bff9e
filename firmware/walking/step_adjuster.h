// step_adjuster.h: the middle level in the walking loop (thesis 5.2, 6.1.1): during a swing,
// re-optimises the swing foot's foothold (and optionally its touchdown time) from the estimated
// CoM state with the walk plan's value function, inside the stepping region.
//
//   StepAdjuster adj;  adj.Configure(config.middle);
//   at liftoff:        adj.BeginSwing(t_s, planned_touchdown_s);
//   every tick:        adj.Update(planner, in, &out);   // re-solves every period_ticks, else holds
//
// The plan's X* and V (Eq. 5.3) are sampled at five equal times along the next stance from the
// WalkPlanner (point mass: the (x, y, xd, yd) block of its 6-D value function, as
// middle::SamplePointMassPlan; LIPM: the same rows). Every input is in the frame the plan is
// followed in (the behaviour removes its Eq. 4.3 offset before calling).
#pragma once

#include <cstdint>

#include "firmware/core/types.h"
#include "firmware/middle/step_timing.h"
#include "firmware/middle/value_samples.h"
#include "firmware/planner/footstep.h"
#include "hal/status.h"

namespace fw::walking {

class WalkPlanner;

// Which middle-level strategies run while walking (sim --middle). Flywheel (5.3) is not built.
enum class MiddleStrategy : std::uint8_t {
  kOff = 0,            // thesis 4.2: the plan's footholds and times, Eq. 4.3 offset only
  kPlacement,          // 5.2: foothold re-optimised, fixed timing
  kTiming,             // 6.1.1: touchdown time only, planned foothold
  kPlacementAndTiming, // 6.1.1: both (Eq. 6.1)
};
const char* MiddleStrategyName(MiddleStrategy s);
inline bool MiddleOptimisesPlacement(MiddleStrategy s) {
  return s == MiddleStrategy::kPlacement || s == MiddleStrategy::kPlacementAndTiming;
}
inline bool MiddleOptimisesTiming(MiddleStrategy s) {
  return s == MiddleStrategy::kTiming || s == MiddleStrategy::kPlacementAndTiming;
}

struct MiddleLevelConfig {
  MiddleStrategy strategy = MiddleStrategy::kOff;
  // Re-optimise every period_ticks ticks of the swing (1: every tick; thesis 5.2.3: every
  // control cycle at 500 Hz). Between solves the last answer is held.
  int period_ticks = 1;
  // Stepping region in the stance foot's frame (5.2.1: +-0.5 m forward, [0.17, 0.6] m
  // lateral). Here forward [-0.35, 0.5] (WalkLimits::max_step_backward_m 0.35) and lateral
  // [0.18, 0.5] m (0.18: sole width 0.134 + 0.03 gap + margin; 0.5 < max_step_width_m 0.55).
  middle::SteppingRegion region{-0.35, 0.5, 0.18, 0.5};
  // w of Eq. 5.3 [cost units / m^2], relative to the walk plan's V (DDP cost units). 3000:
  // with w = 1 to 300 the foothold followed every CoM error of the full robot, also the ones
  // the ID's CoP was already correcting, and backward pushes of 60 N s that the walk absorbs
  // with --middle off fell; 1000 to 10000 recovered all of the README's scan cases that w = 1 did.
  double placement_weight = 3000.0;
  double timing_window_s = 0.05;  // 6.1.1 per-solve window around the previous optimum
  // Shortest single support a re-timed swing may have [s] (nominal 0.7 s at 0.8 s steps). 0.55:
  // at 0.3 and 0.45 the forward and lateral pushes of the README's scan shortened the swing so
  // much that the leg could not follow the descent, landed late and fell (README, step timing).
  double timing_min_s = 0.55;
  double timing_max_extra_s = 0.3;  // at most this much later than planned at liftoff [s]
  // Largest |p - p*| the adjustment may have [m] (the region bounds it too).
  double max_adjustment_m = 0.4;
  // Smoothing (thesis 5.2.4: the optimised foothold oscillates with the CoM velocity estimate
  // and needs "a large amount of smoothing"): the held foothold moves towards the new optimum
  // at most max_rate_mps, and is frozen once the planned touchdown is nearer than freeze_s
  // (the foot is coming down and cannot follow). Evidence: sim push runs, README.
  double max_rate_mps = 1.0;
  double freeze_s = 0.1;
};

// kOk when the strategy is known, period_ticks in [1, 1000], the region non-empty (min < max,
// lateral_min >= 0) and every number finite and non-negative.
Status ValidateMiddleLevelConfig(const MiddleLevelConfig& c);

struct StepAdjusterInput {
  double t_s = 0.0;
  Vec4 com = Vec4::Zero();          // estimated CoM (x, y, xd, yd), plan frame [m, m/s]
  Vec2 stance_xy_m = Vec2::Zero();  // stance sole centre, plan frame [m]
  double stance_yaw_rad = 0.0;
  planner::FootSide stance_side = planner::FootSide::kLeft;
  Vec2 planned_xy_m = Vec2::Zero();  // p*: the step's footstep target [m]
  double planned_touchdown_s = 0.0;  // the touchdown of this swing in the plan in force (absolute) [s]
  double swing_liftoff_s = 0.0;      // actual liftoff of this swing [s]
  double double_support_s = 0.0;     // T_DS after the touchdown [s]
  double next_stance_s = 0.7;        // the plan's single support after it [s]
  double omega_radps = 0.0;          // sqrt(g / z) of the walking height
};

struct StepAdjusterOutput {
  Vec2 foot_xy_m = Vec2::Zero();     // chosen foothold (plan frame) [m]
  Vec2 adjustment_m = Vec2::Zero();  // foot_xy_m - planned_xy_m [m]
  double touchdown_s = 0.0;          // chosen touchdown time (absolute) [s]
  bool solved = false;               // this call ran the optimisation
  int evaluations = 0;               // placement QPs / cost evaluations of this call
  Status status = Status::kOk;       // of the last optimisation
};

// Statuses: kOk; kNotReady (not configured, strategy off, or no plan); kInvalidInput
// (non-finite input, omega <= 0); the timing search's statuses. On any failure the output is
// the held answer of the last good solve of this swing (at the start of a swing: p*, the
// planned touchdown), so the swing target never jumps because of a failed solve.
class StepAdjuster {
 public:
  Status Configure(const MiddleLevelConfig& config);
  const MiddleLevelConfig& config() const { return config_; }
  void BeginSwing(double t_s, double planned_touchdown_s, const Vec2& planned_xy_m);
  Status Update(const WalkPlanner& planner, const StepAdjusterInput& in, StepAdjusterOutput* out);
  std::uint32_t solves() const { return solves_; }
  std::uint32_t failures() const { return failures_; }

 private:
  Status Solve(const WalkPlanner& planner, const StepAdjusterInput& in);

  MiddleLevelConfig config_{};
  bool configured_ = false;
  middle::StepTimingOptimizer timing_;
  middle::StepTimingInput timing_in_{};
  middle::StepTimingOutput timing_out_{};
  middle::ValueSamples samples_{};
  StepAdjusterOutput held_{};
  double planned_touchdown_s_ = 0.0;
  double touchdown_prev_s_ = 0.0;
  int ticks_since_solve_ = 0;
  double last_solve_s_ = 0.0;      // time of the last solve (the swing's liftoff before the first)
  double dt_since_solve_s_ = 0.0;
  std::uint32_t solves_ = 0;
  std::uint32_t failures_ = 0;
};

}  // namespace fw::walking
