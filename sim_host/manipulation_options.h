// manipulation_options.h: the simulation options of the manipulation scenarios (reach,
// keyframes, wall_press; thesis 4.3): their options on sim's CLI11 parser (sim_options.cc) with
// their checks and messages, and the key-frame file reader.
#pragma once

#include <string>
#include <vector>

#include "firmware/core/types.h"

namespace CLI {
class App;
}

namespace fw::sim {

// --nudge t=T,dx=DX,dy=DY,dz=DZ : shifts the hand's goal by (dx, dy, dz) m at time T s (thesis
// 4.3.1 nudging; repeatable).
struct NudgeSpec {
  double t_s = 0.0;
  Vec3 delta_m = Vec3::Zero();
};

struct ManipulationOptions {
  int hand = 1;                       // --hand left|right (0 = left, 1 = right; default right)
  bool have_target = false;
  Vec3 target_m = Vec3::Zero();       // --target X,Y,Z: palm position, world, m
  bool have_target_rpy = false;
  Vec3 target_rpy_rad = Vec3::Zero(); // --target-rpy R,P,Y: palm orientation Rz(Y) Ry(P) Rx(R)
  double move_time_s = 0.0;           // --move-time S (0: the shortest within the hand limits)
  double start_after_s = 0.5;         // --start-after S: commands this long after the hand-over
  std::string keyframes_path;         // --keyframes FILE
  double force_N = 40.0;              // --force N: wall_press normal force
  double wall_x_m = 0.65;             // --wall-x X: the wall's face, world x, m
  bool fall_prevention = true;        // --fall-prevention on|off
  std::vector<NudgeSpec> nudges;      // --nudge (repeatable)
};

// The manipulation options as given on the command line (CLI11 fills them; empty: not given).
struct ManipulationArgs {
  std::string hand, target, target_rpy, move_time, start_after, force, wall_x, keyframes, fall_prevention;
  std::vector<std::string> nudges;
};
// Adds --hand, --target, --target-rpy, --move-time, --start-after, --force, --wall-x,
// --keyframes, --fall-prevention, --nudge to `app` (group "manipulation"), each value checked by
// ParseManipulationOption (a bad one fails the parse with its message).
void AddManipulationOptions(CLI::App* app, ManipulationArgs* args);
// After the parse: the given values into *o, then ValidateManipulationOptions(scenario).
bool ApplyManipulationOptions(const ManipulationArgs& args, const std::string& scenario, ManipulationOptions* o,
                              std::string* error);
// One option of the manipulation scenarios: returns 1 when `name` is one of them and `value`
// parsed (into *o), 0 when it is one of them but the value is bad (*error says why), -1 when
// `name` is not a manipulation option.
int ParseManipulationOption(const std::string& name, const std::string& value, ManipulationOptions* o,
                            std::string* error);
// After parsing: what each scenario needs (reach: --target; keyframes: --keyframes). false with
// *error otherwise.
bool ValidateManipulationOptions(const std::string& scenario, const ManipulationOptions& o, std::string* error);
bool IsManipulationScenario(const std::string& scenario);
// The help text section.
std::string ManipulationHelpText();

// A key-frame file: one configuration per line, the joint values in the firmware's joint order
// (rad), separated by spaces, tabs or commas; '#' starts a comment; blank lines are skipped.
// false with *error = "FILE:LINE: message" (unreadable file, a bad number, a wrong count, no
// frames, more than max_frames).
bool ReadKeyframeFile(const std::string& path, int num_joints, int max_frames, std::vector<std::vector<double>>* frames,
                      std::string* error);

}  // namespace fw::sim
