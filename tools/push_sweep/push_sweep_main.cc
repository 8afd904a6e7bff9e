// push_sweep_main.cc: finds, per horizontal direction, the largest pelvis push impulse the
// whole-body standing controller recovers from (issue 6 criterion: no fall, no step, pelvis
// back within 2 cm within 3 s), by bisection on the impulse of a fixed-duration push.
//
//   build/host/bin/push_sweep [--directions front,back,left,right] [--max NS] [--resolution NS]
//                             [--push-duration S] [--force-comp on|off] [--mass-scale LINK=F]...
//
// Prints every trial and a table: largest recovered and smallest failed impulse per direction.
// Exit status 0, or 2 on a bad option, 1 when a run could not start.
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "tools/push_sweep/push_recovery.h"

namespace {

struct Direction {
  std::string name;
  fw::Vec2 dir;
};

bool ParseDouble(const std::string& s, double* out) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !(v > 0.0)) return false;
  *out = v;
  return true;
}

int Usage(const char* msg) {
  std::fprintf(stderr, "push_sweep: %s\nusage: push_sweep [--directions front,back,left,right] [--max NS] "
                       "[--resolution NS] [--push-duration S] [--force-comp on|off] [--mass-scale LINK=F]...\n", msg);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<Direction> dirs = {{"front", {1, 0}}, {"back", {-1, 0}}, {"left", {0, 1}}, {"right", {0, -1}}};
  double max_Ns = 200.0, resolution_Ns = 2.0;
  fw::sim::SimOptions base;
  base.scenario = "stand";
  fw::tools::PushTrial trial;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      Usage("help");
      return 0;
    }
    if (i + 1 >= argc) return Usage((a + " needs a value").c_str());
    const std::string v = argv[++i];
    if (a == "--directions") {
      std::vector<Direction> chosen;
      std::stringstream ss(v);
      std::string name;
      while (std::getline(ss, name, ',')) {
        bool found = false;
        for (const Direction& d : dirs) {
          if (d.name == name) {
            chosen.push_back(d);
            found = true;
          }
        }
        if (!found) return Usage(("unknown direction '" + name + "'").c_str());
      }
      dirs = chosen;
    } else if (a == "--max") {
      if (!ParseDouble(v, &max_Ns)) return Usage("--max needs a positive number");
    } else if (a == "--resolution") {
      if (!ParseDouble(v, &resolution_Ns)) return Usage("--resolution needs a positive number");
    } else if (a == "--push-duration") {
      if (!ParseDouble(v, &trial.push_dur_s)) return Usage("--push-duration needs a positive number");
    } else if (a == "--force-comp") {
      if (v != "on" && v != "off") return Usage("--force-comp needs on or off");
      base.force_compensation = v == "on";
    } else if (a == "--mass-scale") {
      fw::sim::MassScale m;
      std::string error;
      if (!fw::sim::ParseMassScale(v, &m, &error)) return Usage(error.c_str());
      base.mass_scales.push_back(m);
    } else {
      return Usage(("unknown option '" + a + "'").c_str());
    }
  }
  std::printf("push_sweep: scenario stand, push at the pelvis at t = %.1f s for %.3f s, criterion: no fall, "
              "no step (soles < %.0f mm), pelvis back within %.0f mm within %.1f s\n",
              trial.push_t_s, trial.push_dur_s, 1e3 * trial.step_limit_m, 1e3 * trial.back_within_m, trial.back_by_s);
  struct Row {
    std::string name;
    double recovered, failed;
  };
  std::vector<Row> rows;
  for (const Direction& d : dirs) {
    trial.direction = d.dir;
    double lo = 0.0, hi = max_Ns;
    bool hi_failed = false;
    auto run = [&](double impulse) {
      trial.impulse_Ns = impulse;
      std::string error;
      const fw::tools::PushOutcome o = fw::tools::RunPushTrial(base, trial, &error);
      if (!o.ran) {
        std::fprintf(stderr, "push_sweep: %s\n", error.c_str());
        std::exit(1);
      }
      std::printf("  %-5s %7.1f N s: %-9s pelvis moved %6.1f mm, back in %5.2f s, soles moved %5.1f mm%s%s\n",
                  d.name.c_str(), impulse, o.recovered ? "recovered" : "FAILED", 1e3 * o.max_pelvis_dev_m,
                  o.recover_time_s, 1e3 * o.max_sole_move_m, o.fell ? ", fell" : "", o.fallback ? ", fallback" : "");
      std::fflush(stdout);
      return o.recovered;
    };
    if (run(hi)) {
      rows.push_back({d.name, hi, -1.0});
      continue;
    }
    hi_failed = true;
    while (hi - lo > resolution_Ns) {
      const double mid = 0.5 * (lo + hi);
      if (run(mid)) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    rows.push_back({d.name, lo, hi_failed ? hi : -1.0});
  }
  std::printf("\n  direction   largest recovered   smallest failed   (N s)\n");
  for (const Row& r : rows) {
    if (r.failed < 0.0) {
      std::printf("  %-9s   >= %-15.1f   -\n", r.name.c_str(), r.recovered);
    } else {
      std::printf("  %-9s   %-18.1f   %.1f\n", r.name.c_str(), r.recovered, r.failed);
    }
  }
  return 0;
}
