// manipulation_options.cc: parsing the manipulation scenarios' options and key-frame files.
#include "sim_host/manipulation_options.h"

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "firmware/core/number_parse.h"

namespace fw::sim {
namespace {


bool ToVec3(const std::string& s, Vec3* out) {
  std::vector<std::string> parts;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, ',')) parts.push_back(cur);
  if (parts.size() != 3) return false;
  for (int i = 0; i < 3; ++i) {
    if (!Ok(ParseFiniteReal(parts[static_cast<std::size_t>(i)], &(*out)[i]))) return false;
  }
  return true;
}

bool ParseNudge(const std::string& text, NudgeSpec* n, std::string* error) {
  std::istringstream in(text);
  std::string field;
  bool have_t = false;
  while (std::getline(in, field, ',')) {
    const auto eq = field.find('=');
    double v = 0.0;
    if (eq == std::string::npos || !Ok(ParseFiniteReal(field.substr(eq + 1), &v))) {
      *error = "expected key=number, got '" + field + "'";
      return false;
    }
    const std::string key = field.substr(0, eq);
    if (key == "t" && v >= 0.0) {
      n->t_s = v;
      have_t = true;
    } else if (key == "dx" || key == "dy" || key == "dz") {
      n->delta_m[key[1] - 'x'] = v;
    } else {
      *error = "unknown key '" + key + "' or t < 0 (t, dx, dy, dz)";
      return false;
    }
  }
  if (!have_t) {
    *error = "t=SECONDS is required";
    return false;
  }
  return true;
}

}  // namespace

bool IsManipulationScenario(const std::string& scenario) {
  return scenario == "reach" || scenario == "keyframes" || scenario == "wall_press";
}

namespace {

// The single-valued options and where their text goes.
std::vector<std::pair<const char*, std::string*>> SingleOptions(ManipulationArgs* a) {
  return {{"--hand", &a->hand},           {"--target", &a->target},     {"--target-rpy", &a->target_rpy},
          {"--move-time", &a->move_time}, {"--start-after", &a->start_after}, {"--force", &a->force},
          {"--wall-x", &a->wall_x},       {"--keyframes", &a->keyframes}, {"--fall-prevention", &a->fall_prevention}};
}

const char* OptionHelp(const std::string& name) {
  if (name == "--hand") return "left|right: the hand of reach and wall_press (default right)";
  if (name == "--target") return "X,Y,Z: reach's palm goal, world, m";
  if (name == "--target-rpy") return "R,P,Y: reach's palm orientation Rz(Y) Ry(P) Rx(R), rad (default: keep it)";
  if (name == "--move-time") return "S: hand motion duration (default 0: the shortest within the hand limits)";
  if (name == "--start-after") return "S: commands this long after the hand-over (default 0.5)";
  if (name == "--force") return "N: wall_press normal force (default 40)";
  if (name == "--wall-x") return "X: wall_press's wall face, world x, m (default 0.65)";
  if (name == "--keyframes") return "FILE: keyframes' configurations, one per line, the firmware's joint order (rad)";
  if (name == "--fall-prevention") return "on|off: corrected capture point check (thesis 4.3.4; default on)";
  return "t=T,dx=DX,dy=DY,dz=DZ: shift the hand's goal by (dx, dy, dz) m at T s (repeatable)";
}

// A CLI11 check: "" for a good value, else ParseManipulationOption's message.
CLI::Validator Checked(const std::string& name) {
  return CLI::Validator(
      [name](std::string& v) {
        ManipulationOptions scratch;
        std::string error;
        return ParseManipulationOption(name, v, &scratch, &error) == 1 ? std::string() : error;
      },
      "", "");
}

}  // namespace

void AddManipulationOptions(CLI::App* app, ManipulationArgs* args) {
  for (const auto& [name, value] : SingleOptions(args)) {
    app->add_option(name, *value, OptionHelp(name))->check(Checked(name))->group("manipulation");
  }
  app->add_option("--nudge", args->nudges, OptionHelp("--nudge"))->check(Checked("--nudge"))->group("manipulation");
}

bool ApplyManipulationOptions(const ManipulationArgs& args, const std::string& scenario, ManipulationOptions* o,
                              std::string* error) {
  ManipulationArgs a = args;
  ManipulationOptions opt = *o;
  for (const auto& [name, value] : SingleOptions(&a)) {
    if (value->empty()) continue;
    if (!IsManipulationScenario(scenario)) {
      *error = std::string(name) + ": only the manipulation scenarios (reach, keyframes, wall_press) take it";
      return false;
    }
    if (ParseManipulationOption(name, *value, &opt, error) != 1) {
      *error = std::string(name) + ": " + *error;
      return false;
    }
  }
  if (!a.nudges.empty() && !IsManipulationScenario(scenario)) {
    *error = "--nudge: only the manipulation scenarios (reach, keyframes, wall_press) take it";
    return false;
  }
  for (const std::string& n : a.nudges) {
    if (ParseManipulationOption("--nudge", n, &opt, error) != 1) {
      *error = "--nudge: " + *error;
      return false;
    }
  }
  if (!ValidateManipulationOptions(scenario, opt, error)) return false;
  *o = opt;
  return true;
}

int ParseManipulationOption(const std::string& name, const std::string& value, ManipulationOptions* o,
                            std::string* error) {
  if (name == "--hand") {
    if (value != "left" && value != "right") {
      *error = "needs left or right, got '" + value + "'";
      return 0;
    }
    o->hand = value == "left" ? 0 : 1;
    return 1;
  }
  if (name == "--target" || name == "--target-rpy") {
    Vec3 v;
    if (!ToVec3(value, &v)) {
      *error = "needs three finite numbers X,Y,Z, got '" + value + "'";
      return 0;
    }
    if (name == "--target") {
      o->target_m = v;
      o->have_target = true;
    } else {
      o->target_rpy_rad = v;
      o->have_target_rpy = true;
    }
    return 1;
  }
  auto real = [&](double* dst, double lo, double hi, const char* what) {
    double x = 0.0;
    if (!Ok(ParseFiniteReal(value, &x)) || x < lo || x > hi) {
      std::ostringstream s;
      s << "needs " << what << " in [" << lo << ", " << hi << "], got '" << value << "'";
      *error = s.str();
      return 0;
    }
    *dst = x;
    return 1;
  };
  if (name == "--move-time") return real(&o->move_time_s, 0.0, 1000.0, "seconds");
  if (name == "--start-after") return real(&o->start_after_s, 0.0, 1000.0, "seconds");
  if (name == "--force") return real(&o->force_N, 0.0, 500.0, "newtons");
  if (name == "--wall-x") return real(&o->wall_x_m, 0.2, 5.0, "metres");
  if (name == "--keyframes") {
    if (value.empty()) {
      *error = "needs a file name";
      return 0;
    }
    o->keyframes_path = value;
    return 1;
  }
  if (name == "--fall-prevention") {
    if (value != "on" && value != "off") {
      *error = "needs on or off, got '" + value + "'";
      return 0;
    }
    o->fall_prevention = value == "on";
    return 1;
  }
  if (name == "--nudge") {
    NudgeSpec n;
    if (!ParseNudge(value, &n, error)) return 0;
    o->nudges.push_back(n);
    return 1;
  }
  return -1;
}

bool ValidateManipulationOptions(const std::string& scenario, const ManipulationOptions& o, std::string* error) {
  if (scenario == "reach" && !o.have_target) {
    *error = "--scenario reach needs --target X,Y,Z (world, m)";
    return false;
  }
  if (scenario == "keyframes" && o.keyframes_path.empty()) {
    *error = "--scenario keyframes needs --keyframes FILE";
    return false;
  }
  return true;
}

std::string ManipulationHelpText() {
  return R"(manipulation (thesis 4.3: IK solves the desired full state, ID stabilises it; flat ground,
whole-body control after the hold-posture start-up; commands --start-after s after the hand-over):
  reach      the hand (--hand left|right, default right) to --target X,Y,Z (world, m; the robot
             stands at the origin facing +x) and hold it; --target-rpy R,P,Y (rad) also sets
             the palm orientation Rz(Y) Ry(P) Rx(R); --move-time S (default: the shortest within
             0.25 m/s); --nudge t=T,dx=..,dy=..,dz=.. shifts the goal while it moves (repeatable)
  keyframes  plays --keyframes FILE: one configuration per line, joint values in the firmware's
             joint order (rad), '#' comments; timed by the centroidal momentum bound
  wall_press the hand against a wall at x = --wall-x (default 0.65 m) with --force N (default 40)
  --fall-prevention on|off   corrected capture point check (default on); use with a sustained
             --push ... body=r_hand ... during reach
)";
}

bool ReadKeyframeFile(const std::string& path, int num_joints, int max_frames, std::vector<std::vector<double>>* frames,
                      std::string* error) {
  frames->clear();
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot open the key-frame file";
    return false;
  }
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    for (char& c : line) {
      if (c == ',' || c == '\t' || c == '\r') c = ' ';
    }
    std::istringstream fields(line);
    std::vector<double> values;
    std::string tok;
    while (fields >> tok) {
      double v = 0.0;
      if (!Ok(ParseFiniteReal(tok, &v))) {
        *error = where + "'" + tok + "' is not a finite number";
        return false;
      }
      values.push_back(v);
    }
    if (values.empty()) continue;
    if (static_cast<int>(values.size()) != num_joints) {
      *error = where + std::to_string(values.size()) + " joint values, the firmware has " + std::to_string(num_joints);
      return false;
    }
    if (static_cast<int>(frames->size()) >= max_frames) {
      *error = where + "more than " + std::to_string(max_frames) + " key frames";
      return false;
    }
    frames->push_back(values);
  }
  if (frames->empty()) {
    *error = path + ": no key frames";
    return false;
  }
  return true;
}

}  // namespace fw::sim
