// middle_fixtures.h: a walk-in-place LIPM plan and value samples shared by the middle tests.
#pragma once

#include <memory>

#include "firmware/middle/value_samples.h"
#include "firmware/planner/com_planner.h"

namespace middle_test {

// Walking in place (thesis 5.2.2): left stance at y = +0.17 from t = 0, then right, left, ...
// 0.34 m apart laterally every 0.5 s, horizon 2.5 s.
inline fw::planner::PlanRequest WalkInPlace() {
  fw::planner::PlanRequest r;
  r.horizon_s = 2.5;
  for (int i = 0; i < 6; ++i) {
    fw::planner::Footstep f;
    const bool left = (i % 2) == 0;
    f.side = left ? fw::planner::FootSide::kLeft : fw::planner::FootSide::kRight;
    f.pos_m = fw::Vec3(0.0, left ? 0.17 : -0.17, 0.0);
    f.touchdown_s = 0.5 * i;
    (void)r.footsteps.PushBack(f);
  }
  return r;
}

struct PlannedWalk {
  std::unique_ptr<fw::planner::LipmPlanner> planner = std::make_unique<fw::planner::LipmPlanner>();
  std::unique_ptr<fw::planner::LipmPlanner::Plan> plan =
      std::make_unique<fw::planner::LipmPlanner::Plan>();
  fw::middle::ValueSamples samples{};
};

// Plans from the CoM at the middle, moving left at the periodic gait's speed (found by the
// plan itself being close to periodic), and samples the stance after the touchdown at 0.5 s.
inline std::unique_ptr<PlannedWalk> MakePlannedWalk() {
  auto w = std::make_unique<PlannedWalk>();
  fw::planner::LipmModel::State x0(0.0, 0.0, 0.0, 0.35);
  (void)w->planner->MakePlan(WalkInPlace(), x0, *w->plan);
  (void)fw::middle::SampleLipmPlan(*w->plan, 0.5, 0.5, w->samples);
  return w;
}

}  // namespace middle_test
