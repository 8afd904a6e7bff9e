// walk_push_experiment.h: walking in place with the foot placement controller and a lateral
// push during left single stance (thesis 5.2.2, Fig. 5.1).
#pragma once

#include <vector>

#include "tools/experiments/lipm_walking_sim.h"

namespace experiments {

struct WalkPushOptions {
  double push_time_s = 3.2;   // during the left stance [3.0, 3.5) s
  double push_dv_mps = 0.4;   // +y (towards the left): 72 N s on 180 kg
  double end_s = 8.0;
  int max_recovery_steps = 6;  // "recover within a few steps"
};

struct WalkPushResult {
  bool pass = false;
  bool fell = false;
  int steps_to_recover = -1;       // after the push, until the gait is periodic again
  double first_step_width_m = 0.0;   // |lateral offset| of the first step after the push
  double second_step_width_m = 0.0;  // ... of the second
  double nominal_step_width_m = 0.0;  // periodic gait before the push
  double min_width_m = 0.0;          // stepping region bounds (5.2.1)
  double max_width_m = 0.0;
  bool cop_saturated_after_push = false;  // the stance CoP hit the foot edge right after it
  bool two_step_pattern = false;  // narrow step at the bound, then a wider-than-nominal step
  std::vector<TickRecord> ticks;
  std::vector<StepRecord> steps;
};

WalkPushResult RunWalkPush(const WalkPushOptions& options);

}  // namespace experiments
