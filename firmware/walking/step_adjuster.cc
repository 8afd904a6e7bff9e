// step_adjuster.cc: value samples from the walk plan, the receding-horizon foothold / touchdown
// search of the current swing, and the held answer between solves.
#include "firmware/walking/step_adjuster.h"

#include <algorithm>
#include <cmath>

#include "firmware/middle/lipm_transition.h"
#include "firmware/walking/walk_planner.h"

namespace fw::walking {
namespace {

// Samples X* and V of the plan at liftoff_s + i stance_s / 5, i = 1..5: rows (x, y, xd, yd) of
// the 6-D CoM state (0, 1, 3, 4).
Status SampleWalkPlan(const WalkPlanner& planner, double liftoff_s, double stance_s, middle::ValueSamples* out) {
  constexpr int kIdx[4] = {0, 1, 3, 4};
  for (int i = 0; i < middle::kNumValueSamples; ++i) {
    const double t = stance_s * (i + 1) / middle::kNumValueSamples;
    ComPlanPoint p;
    const Status s = planner.Sample(liftoff_s + t, &p);
    if (!Ok(s)) return s;
    const auto k = static_cast<std::size_t>(i);
    out->t_after_liftoff_s[k] = t;
    for (int r = 0; r < 4; ++r) {
      out->x_nom[k](r) = p.x_nom(kIdx[r]);
      for (int c = 0; c < 4; ++c) out->vxx[k](r, c) = p.vxx(kIdx[r], kIdx[c]);
    }
    if (!out->x_nom[k].allFinite() || !out->vxx[k].allFinite()) return Status::kNumericalFailure;
  }
  return Status::kOk;
}

bool InputFinite(const StepAdjusterInput& in) {
  return std::isfinite(in.t_s) && in.com.allFinite() && in.stance_xy_m.allFinite() && std::isfinite(in.stance_yaw_rad) &&
         in.planned_xy_m.allFinite() && std::isfinite(in.planned_touchdown_s) && std::isfinite(in.swing_liftoff_s) &&
         std::isfinite(in.double_support_s) && in.double_support_s >= 0.0 && std::isfinite(in.next_stance_s) &&
         in.next_stance_s > 0.0 && std::isfinite(in.omega_radps) && in.omega_radps > 0.0;
}

}  // namespace

const char* MiddleStrategyName(MiddleStrategy s) {
  switch (s) {
    case MiddleStrategy::kOff: return "off";
    case MiddleStrategy::kPlacement: return "placement";
    case MiddleStrategy::kTiming: return "timing";
    case MiddleStrategy::kPlacementAndTiming: return "placement_timing";
  }
  return "unknown";
}

Status ValidateMiddleLevelConfig(const MiddleLevelConfig& c) {
  const bool known = c.strategy == MiddleStrategy::kOff || c.strategy == MiddleStrategy::kPlacement ||
                     c.strategy == MiddleStrategy::kTiming || c.strategy == MiddleStrategy::kPlacementAndTiming;
  if (!known || c.period_ticks < 1 || c.period_ticks > 1000) return Status::kInvalidInput;
  const middle::SteppingRegion& r = c.region;
  const double values[] = {r.lateral_min_m,    r.lateral_max_m,      c.placement_weight, c.timing_window_s,
                           c.timing_min_s,     c.timing_max_extra_s, c.max_adjustment_m, c.max_rate_mps,
                           c.freeze_s};
  for (double v : values) {
    if (!std::isfinite(v) || v < 0.0) return Status::kInvalidInput;
  }
  if (!std::isfinite(r.forward_min_m) || !std::isfinite(r.forward_max_m) || !(r.forward_min_m < r.forward_max_m) ||
      !(r.lateral_min_m < r.lateral_max_m)) {
    return Status::kInvalidInput;
  }
  return Status::kOk;
}

Status StepAdjuster::Configure(const MiddleLevelConfig& config) {
  configured_ = false;
  if (!Ok(ValidateMiddleLevelConfig(config))) return Status::kInvalidInput;
  config_ = config;
  configured_ = true;
  solves_ = failures_ = 0;
  return Status::kOk;
}

void StepAdjuster::BeginSwing(double t_s, double planned_touchdown_s, const Vec2& planned_xy_m) {
  (void)t_s;
  planned_touchdown_s_ = planned_touchdown_s;
  touchdown_prev_s_ = planned_touchdown_s;
  held_ = StepAdjusterOutput{};
  held_.foot_xy_m = planned_xy_m;
  held_.touchdown_s = planned_touchdown_s;
  held_.status = Status::kNotReady;
  ticks_since_solve_ = config_.period_ticks;  // the first tick of the swing solves
  last_solve_s_ = t_s;
}

Status StepAdjuster::Solve(const WalkPlanner& planner, const StepAdjusterInput& in) {
  if (!InputFinite(in)) return Status::kInvalidInput;
  const double ttd_planned = std::max(in.planned_touchdown_s - in.t_s, 0.0);
  // The value samples along the next stance, phase-aligned to the planned touchdown (the plan's
  // own timing; a re-timed touchdown shifts X_LO, not the samples: Eq. 6.1).
  const double next_liftoff = in.t_s + ttd_planned + in.double_support_s;
  Status s = SampleWalkPlan(planner, next_liftoff, in.next_stance_s, &samples_);
  if (!Ok(s)) return s;
  // Deviation form: the targets become what Eq. 5.1-5.2 predict from the plan's own state now
  // with the planned foothold, so the residual X_i - X*_i = A_i dX_LO + B_i (p - p*) with dX the
  // estimate's deviation from the plan. (The walk plan's CoP moves within the foot and its
  // dynamics are the point mass: against the raw X*_i the point-foot LIPM's mismatch alone moved
  // the nominal foothold 18 cm forward in `sim --scenario walk`.) Equals Eq. 5.3 when the plan is
  // itself a point-foot LIPM.
  ComPlanPoint now;
  s = planner.Sample(in.t_s, &now);
  if (!Ok(s)) return s;
  const Vec4 x_plan(now.x_nom(0), now.x_nom(1), now.x_nom(3), now.x_nom(4));
  // The plan's own stance foothold (its CoP anchor in force now): a stance foot that landed
  // elsewhere (an adjusted step) enters the residual through B(t_TD) (stance - anchor).
  Vec2 anchor = in.stance_xy_m;
  if (const planner::PlanRequest* r = planner.active_request()) {
    for (const planner::Footstep& f : r->footsteps) {
      if (f.touchdown_s <= in.t_s) anchor = f.pos_m.head<2>();
    }
  }
  Vec4 x_lo = middle::LipmPropagate(in.omega_radps, x_plan, anchor, ttd_planned);
  x_lo.head<2>() += in.double_support_s * x_lo.tail<2>();
  for (int i = 0; i < middle::kNumValueSamples; ++i) {
    const auto k = static_cast<std::size_t>(i);
    samples_.x_nom[k] = middle::LipmPropagate(in.omega_radps, x_lo, in.planned_xy_m, samples_.t_after_liftoff_s[k]);
  }
  if (!x_plan.allFinite()) return Status::kNumericalFailure;
  middle::FootPlacementInput& p = timing_in_.placement;
  p.com = in.com;
  p.stance_xy_m = in.stance_xy_m;
  p.stance_yaw_rad = in.stance_yaw_rad;
  p.stance_side = in.stance_side;
  p.time_to_touchdown_s = ttd_planned;
  p.double_support_s = in.double_support_s;
  p.planned_xy_m = in.planned_xy_m;
  p.placement_weight = config_.placement_weight;
  p.omega_radps = in.omega_radps;
  p.region = config_.region;
  p.samples = &samples_;
  timing_in_.optimise_placement = MiddleOptimisesPlacement(config_.strategy);
  timing_in_.optimise_timing = MiddleOptimisesTiming(config_.strategy);
  if (timing_in_.optimise_timing) {
    // 6.1.1 window around the previous optimum, within [liftoff + timing_min_s, planned +
    // timing_max_extra_s] and not in the past.
    middle::TimingBounds b = middle::StepTimingBounds(touchdown_prev_s_ - in.t_s, config_.timing_window_s, 2.0);
    const double lo = std::max(in.swing_liftoff_s + config_.timing_min_s - in.t_s, 0.0);
    // planned_touchdown_s_: the step's touchdown when it lifted off (the plan in force may have
    // been re-timed since, in.planned_touchdown_s), so the lengthening is bounded per step.
    const double hi = std::max(planned_touchdown_s_ + config_.timing_max_extra_s - in.t_s, lo);
    b.min_s = std::clamp(b.min_s, lo, hi);
    b.max_s = std::clamp(b.max_s, lo, hi);
    timing_in_.bounds = b;
  }
  s = timing_.Solve(timing_in_, timing_out_);
  if (!Ok(s)) return s;
  Vec2 d = timing_out_.placement.foot_xy_m - in.planned_xy_m;
  const double n = d.norm();
  if (n > config_.max_adjustment_m) d *= config_.max_adjustment_m / n;
  // Rate limit from the held answer (the step's p* at the start of the swing).
  const double step_max = config_.max_rate_mps * dt_since_solve_s_;
  const Vec2 change = d - held_.adjustment_m;
  if (change.norm() > step_max) d = held_.adjustment_m + change * (step_max / change.norm());
  held_.foot_xy_m = in.planned_xy_m + d;
  held_.adjustment_m = d;
  held_.touchdown_s = in.t_s + timing_out_.time_to_touchdown_s;
  held_.evaluations = timing_out_.evaluations;
  touchdown_prev_s_ = held_.touchdown_s;
  return Status::kOk;
}

Status StepAdjuster::Update(const WalkPlanner& planner, const StepAdjusterInput& in, StepAdjusterOutput* out) {
  held_.solved = false;
  held_.evaluations = 0;
  if (!configured_ || config_.strategy == MiddleStrategy::kOff) {
    *out = held_;
    return Status::kNotReady;
  }
  // Frozen near the touchdown the swing is heading for: the chosen one when the timing is
  // optimised (the swing is re-timed to it), the plan's otherwise.
  const double touchdown_s = MiddleOptimisesTiming(config_.strategy) ? held_.touchdown_s : in.planned_touchdown_s;
  const bool frozen = touchdown_s - in.t_s < config_.freeze_s && held_.status != Status::kNotReady;
  if (++ticks_since_solve_ >= config_.period_ticks && !frozen) {
    dt_since_solve_s_ = std::isfinite(in.t_s - last_solve_s_) ? std::max(in.t_s - last_solve_s_, 0.0) : 0.0;
    last_solve_s_ = in.t_s;
    ticks_since_solve_ = 0;
    const Status s = planner.has_plan() ? Solve(planner, in) : Status::kNotReady;
    held_.solved = true;
    held_.status = s;
    ++solves_;
    if (!Ok(s)) ++failures_;
  }
  *out = held_;
  return held_.status;
}

}  // namespace fw::walking
