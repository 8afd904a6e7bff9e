// walk_options.h: the walking options of `sim` (--walk-speed, --footsteps, ...) and the
// footstep file reader.
#pragma once

#include <string>

#include "firmware/walking/motion_command.h"

namespace CLI {
class App;
}

namespace fw::sim {

struct WalkOptions {
  double speed_mps = 0.4;      // --walk-speed
  double lateral_mps = 0.0;    // --walk-lateral
  double turn_radps = 0.0;     // --walk-turn
  double step_time_s = 0.0;    // --step-time (0: the controller's default, 0.8 s)
  double distance_m = 0.0;     // --walk-distance (0: walk until the end of the run)
  std::string footsteps_path;  // --footsteps FILE
  std::string planner = "point_mass";  // --planner point_mass|lipm
  double value_weight = -1.0;  // --value-function W (ID weight w_V of Eq. 3.22; < 0: default)
  double command_t_s = 0.0;    // --walk-start T: command time (0: as soon as the controller balances)
  double middle_weight = -1.0;  // --middle-weight W: w of Eq. 5.3 (< 0: the firmware default)
  std::string middle = "off";  // --middle off|placement|timing|all (walk, step_adjuster.h)|flywheel (stand, one_foot)
};

// Adds the walking options to sim's CLI11 parser (group "walking (scenario walk)"), bound to *w.
// A bad value fails the parse with "--OPTION: needs UNIT in [LO, HI], got 'VALUE'".
void AddWalkOptions(CLI::App* app, WalkOptions* w);

// Reads a footstep file: one footstep per line, `x y z yaw side [duration]` (m, rad, side `left`
// / `right` or `l` / `r`, s), `#` starts a comment, blank lines ignored. Coordinates are the
// controller's world frame: origin at the midpoint of the soles at start-up, x forward, z the
// ground at start. false with *error naming file:line and what is wrong.
bool LoadFootstepFile(const std::string& path, walking::FootstepList* list, std::string* error);

}  // namespace fw::sim
