// value_samples.cc: sampling a plan's value function along the next stance.
#include "firmware/middle/value_samples.h"

#include <cmath>

namespace fw::middle {

namespace {

bool TimesValid(double liftoff_s, double stance_s) {
  return std::isfinite(liftoff_s) && std::isfinite(stance_s) && stance_s > 0.0;
}

}  // namespace

Status SampleLipmPlan(const planner::NominalPlan<planner::LipmModel>& plan, double liftoff_s,
                      double stance_s, ValueSamples& out) {
  if (!plan.valid) return Status::kNotReady;
  if (!TimesValid(liftoff_s, stance_s)) return Status::kInvalidInput;
  for (int i = 0; i < kNumValueSamples; ++i) {
    const double t = stance_s * (i + 1) / kNumValueSamples;
    planner::PlanSample<planner::LipmModel> s;
    const Status st = plan.Sample(liftoff_s + t, s);
    if (st != Status::kOk) return st;
    out.t_after_liftoff_s[static_cast<std::size_t>(i)] = t;
    out.x_nom[static_cast<std::size_t>(i)] = s.x;
    out.vxx[static_cast<std::size_t>(i)] = s.vxx;
  }
  return Status::kOk;
}

Status SamplePointMassPlan(const planner::NominalPlan<planner::PointMassModel>& plan,
                           double liftoff_s, double stance_s, ValueSamples& out) {
  if (!plan.valid) return Status::kNotReady;
  if (!TimesValid(liftoff_s, stance_s)) return Status::kInvalidInput;
  constexpr int kIdx[4] = {0, 1, 3, 4};  // x, y, xd, yd in the point-mass state
  for (int i = 0; i < kNumValueSamples; ++i) {
    const double t = stance_s * (i + 1) / kNumValueSamples;
    planner::PlanSample<planner::PointMassModel> s;
    const Status st = plan.Sample(liftoff_s + t, s);
    if (st != Status::kOk) return st;
    const auto k = static_cast<std::size_t>(i);
    out.t_after_liftoff_s[k] = t;
    for (int r = 0; r < 4; ++r) {
      out.x_nom[k](r) = s.x(kIdx[r]);
      for (int c = 0; c < 4; ++c) out.vxx[k](r, c) = s.vxx(kIdx[r], kIdx[c]);
    }
  }
  return Status::kOk;
}

}  // namespace fw::middle
