// run_verdict.cc: the outcome of a run.
#include "sim_host/run_verdict.h"

#include <cstdio>

namespace fw::sim {

Verdict JudgeRun(const SimOptions& options, const RunStats& s) {
  Verdict v;
  char why[160];
  const double z0 = s.pelvis_z_start_m;
  const double drift = (s.pelvis_xy_final_m - s.pelvis_xy_start_m).norm();
  if (options.terrain == "space") {
    v.outcome = Outcome::kFloating;
    v.text = "floating (no ground)";
    return v;
  }
  if (s.pelvis_z_min_m < 0.5 * z0 || s.pelvis_z_final_m < 0.8 * z0 || s.pelvis_tilt_final_rad > 0.5) {
    v.outcome = Outcome::kFell;
    std::snprintf(why, sizeof(why), "FELL (pelvis min %.2f m, final %.2f m of %.2f m at the start, final tilt %.2f rad)",
                  s.pelvis_z_min_m, s.pelvis_z_final_m, z0, s.pelvis_tilt_final_rad);
  } else if (s.pelvis_z_max_m > z0 + 0.25 || s.pelvis_z_final_m > 1.2 * z0) {
    v.outcome = Outcome::kLeftTheGround;
    std::snprintf(why, sizeof(why), "LEFT THE GROUND (pelvis max %.2f m, final %.2f m; %.2f m at the start)",
                  s.pelvis_z_max_m, s.pelvis_z_final_m, z0);
  } else if (drift > 0.5) {
    v.outcome = Outcome::kDrifted;
    std::snprintf(why, sizeof(why), "DRIFTED (pelvis %.2f m from its start on the ground)", drift);
  } else {
    v.text = "standing";
    return v;
  }
  v.text = why;
  v.exit_status = 1;
  return v;
}

}  // namespace fw::sim
