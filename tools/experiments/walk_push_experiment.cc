// walk_push_experiment.cc: Fig. 5.1 scenario and its outcome checks.
#include "tools/experiments/walk_push_experiment.h"

#include <cmath>

namespace experiments {

WalkPushResult RunWalkPush(const WalkPushOptions& o) {
  WalkPushResult res;
  WalkingConfig cfg;  // 5.2.2: z = 0.88 m, 0.34 m apart, 0.5 s cycle, no double support
  cfg.gait = Gait::kInPlaceY;
  cfg.stepping.strategy = fw::middle::SteppingStrategy::kPlacementOnly;  // Ch. 5: fixed timing
  LipmWalkingSim sim(cfg);
  sim.set_log_ticks(true);
  (void)sim.Start(fw::Vec4(0.0, 0.0, 0.0, 0.38));
  (void)sim.RunUntil(o.push_time_s);
  const std::size_t before = sim.steps().size();
  const StepShape ref = ShapeOf(sim.steps(), before - 1, cfg.gait);
  res.nominal_step_width_m = std::fabs(sim.steps()[before - 1].offset_m(1));
  const bool left_stance = sim.stance().side == fw::planner::FootSide::kLeft;
  sim.Push(fw::Vec2(0.0, o.push_dv_mps));
  (void)sim.RunUntil(o.end_s);
  res.fell = sim.Fallen();
  res.ticks = sim.ticks();
  res.steps = sim.steps();
  res.min_width_m = cfg.stepping.region.lateral_min_m;
  res.max_width_m = cfg.stepping.region.lateral_max_m;
  // CoP saturation at the first tick after the push.
  for (const TickRecord& t : res.ticks) {
    if (t.t_s >= o.push_time_s - 1e-9) {
      res.cop_saturated_after_push = t.cop_saturated;
      break;
    }
  }
  if (res.steps.size() >= before + 2) {
    res.first_step_width_m = std::fabs(res.steps[before].offset_m(1));
    res.second_step_width_m = std::fabs(res.steps[before + 1].offset_m(1));
  }
  int close_run = 0;
  for (std::size_t i = before; i < res.steps.size(); ++i) {
    if (ShapesClose(ShapeOf(res.steps, i, cfg.gait), ref)) {
      if (++close_run == 2) {
        res.steps_to_recover = static_cast<int>(i - before) - 1;
        break;
      }
    } else {
      close_run = 0;
    }
  }
  // Thesis 5.2.2: put the right foot down as close as possible to the left (the 0.17 m bound),
  // then take a large left side step.
  res.two_step_pattern = left_stance &&
                         std::fabs(res.first_step_width_m - res.min_width_m) < 1e-6 &&
                         res.second_step_width_m > res.nominal_step_width_m + 0.05;
  res.pass = !res.fell && left_stance && res.two_step_pattern && res.cop_saturated_after_push &&
             res.steps_to_recover >= 0 && res.steps_to_recover <= o.max_recovery_steps;
  return res;
}

}  // namespace experiments
