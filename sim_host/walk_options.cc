// walk_options.cc: parsing of the walking options and of footstep files.
#include "sim_host/walk_options.h"

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

namespace fw::sim {
namespace {

bool ParseReal(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (errno != 0 || end != s.c_str() + s.size()) return false;
  *out = v;  // non-finite values pass: the firmware's command check is what rejects them
  return true;
}

// A real in [lo, hi] (CLI11 validator: "" for a good value, else the message).
CLI::Validator RealIn(double lo, double hi, const char* what) {
  return CLI::Validator(
      [=](std::string& v) {
        double x = 0.0;
        if (ParseReal(v, &x) && std::isfinite(x) && x >= lo && x <= hi) return std::string();
        std::ostringstream s;
        s << "needs " << what << " in [" << lo << ", " << hi << "], got '" << v << "'";
        return s.str();
      },
      "", "");
}

}  // namespace

void AddWalkOptions(CLI::App* app, WalkOptions* w) {
  // Wide ranges on purpose: values beyond the robot's limits reach the firmware, which saturates
  // and counts them (the issue's bad-input behaviour); only nonsense is refused here.
  const char* group = "walking (scenario walk)";
  app->add_option("--walk-speed", w->speed_mps, "forward speed, m/s (default 0.4)")
      ->check(RealIn(-100, 100, "m/s"))
      ->group(group);
  app->add_option("--walk-lateral", w->lateral_mps, "sideways speed, m/s, left positive (default 0)")
      ->check(RealIn(-100, 100, "m/s"))
      ->group(group);
  app->add_option("--walk-turn", w->turn_radps, "turn rate, rad/s, left positive (default 0)")
      ->check(RealIn(-100, 100, "rad/s"))
      ->group(group);
  app->add_option("--step-time", w->step_time_s, "touchdown-to-touchdown time of a step, s (default 0.8)")
      ->check(RealIn(0, 100, "seconds"))
      ->group(group);
  app->add_option("--walk-distance", w->distance_m, "stop and stand after M metres of walking (default: walk to the end)")
      ->check(RealIn(0, 1e6, "metres"))
      ->group(group);
  app->add_option("--walk-start", w->command_t_s, "send the command at T s (default: as soon as the controller balances)")
      ->check(RealIn(0, 1e6, "seconds"))
      ->group(group);
  app->add_option("--footsteps", w->footsteps_path,
                  "walk a footstep list instead: one per line `x y z yaw side [duration]` (m, rad, left|right, s; "
                  "`#` comments; the controller's world frame: origin at the midpoint of the soles at start-up, x "
                  "forward)")
      ->check(CLI::Validator([](std::string& v) { return v.empty() ? std::string("needs a file name") : std::string(); },
                             "", ""))
      ->group(group);
  app->add_option("--planner", w->planner, "CoM planner: point_mass (DDP on Eq. 2.1, default) or lipm")
      ->check(CLI::Validator(
          [](std::string& v) {
            return v == "point_mass" || v == "lipm" ? std::string() : "needs point_mass or lipm, got '" + v + "'";
          },
          "", ""))
      ->group(group);
  app->add_option("--middle", w->middle,
                  "middle level (thesis Ch. 5, 6.1.1): off (default); while walking placement (the swing's "
                  "foothold re-optimised every tick from the estimated CoM with the plan's value function), "
                  "timing (its touchdown time, Eq. 6.1, on the planned foothold) or all (placement + timing); "
                  "--scenario stand: placement takes recovery steps when a push moves the capture point out of "
                  "the support (firmware/walking/recovery_step.h); stand and one_foot: flywheel (the LIP+flywheel "
                  "QPs of 5.3 set CoP, angular momentum rate and torso lean)")
      ->check(CLI::Validator(
          [](std::string& v) {
            if (v == "off" || v == "placement" || v == "timing" || v == "all" || v == "flywheel") return std::string();
            return "needs off, placement, timing, all or flywheel, got '" + v + "'";
          },
          "", ""))
      ->group(group);
  app->add_option("--middle-weight", w->middle_weight,
                  "w of Eq. 5.3, the foothold's pull towards the planned footstep (default: the firmware's, "
                  "walking::MiddleLevelConfig)")
      ->check(RealIn(0, 1e9, "a weight"))
      ->group(group);
  app->add_option("--value-function", w->value_weight, "weight of the ID QP's value-function term (Eq. 3.22; default 0: off)")
      ->check(RealIn(0, 1e6, "a weight"))
      ->group(group);
}

bool LoadFootstepFile(const std::string& path, walking::FootstepList* list, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot open";
    return false;
  }
  list->Clear();
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string where = path + ":" + std::to_string(number) + ": ";
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream fields(line);
    std::vector<std::string> f;
    std::string word;
    while (fields >> word) f.push_back(word);
    if (f.empty()) continue;
    if (f.size() != 5 && f.size() != 6) {
      *error = where + "expected `x y z yaw side [duration]`, got " + std::to_string(f.size()) + " fields";
      return false;
    }
    walking::FootstepTarget s;
    double v[4] = {0, 0, 0, 0};
    const char* names[4] = {"x", "y", "z", "yaw"};
    for (int i = 0; i < 4; ++i) {
      if (!ParseReal(f[static_cast<std::size_t>(i)], &v[i])) {
        *error = where + names[i] + " is not a number: '" + f[static_cast<std::size_t>(i)] + "'";
        return false;
      }
    }
    s.pose.pos_m = Vec3(v[0], v[1], v[2]);
    s.pose.yaw_rad = v[3];
    const std::string& side = f[4];
    if (side == "left" || side == "l" || side == "L") {
      s.side = walking::FootSide::kLeft;
    } else if (side == "right" || side == "r" || side == "R") {
      s.side = walking::FootSide::kRight;
    } else {
      *error = where + "side must be left or right, got '" + side + "'";
      return false;
    }
    if (f.size() == 6 && !ParseReal(f[5], &s.duration_s)) {
      *error = where + "duration is not a number: '" + f[5] + "'";
      return false;
    }
    if (list->PushBack(s) != Status::kOk) {
      *error = where + "more than " + std::to_string(walking::kMaxCommandFootsteps) + " footsteps";
      return false;
    }
  }
  if (list->empty()) {
    *error = path + ": no footsteps";
    return false;
  }
  return true;
}

}  // namespace fw::sim
