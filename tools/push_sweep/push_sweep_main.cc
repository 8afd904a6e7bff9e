// push_sweep_main.cc: finds, per horizontal direction, the largest pelvis push impulse the
// whole-body standing controller recovers from (issue 6 criterion: no fall, no step, pelvis
// back within 2 cm within 3 s), by bisection on the impulse of a fixed-duration push.
//
//   build/host/bin/push_sweep [--directions front,back,left,right] [--max NS] [--resolution NS]
//                             [--push-duration S] [--force-comp on|off] [--mass-scale LINK=F]...
//
// Prints every trial and a table: largest recovered and smallest failed impulse per direction.
// Exit status 0, 2 on a bad option, 1 when a run could not start or the plant did not receive
// the impulse asked for.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "tools/cli/cli_options.h"
#include "tools/push_sweep/push_recovery.h"

namespace {

struct Direction {
  std::string name;
  fw::Vec2 dir;
};

// Largest impulse a sweep may ask for, N s: 5000 N s moves the 174 kg robot at 29 m/s, far beyond
// any recovery; the plant (ODE) aborts on forces near 1e150 N (--max inf crashed it).
constexpr double kMaxImpulse_Ns = 5000.0;
// Finest resolution, N s: the bisection then ends after at most log2(5000 / 1e-3) = 23 trials
// (a resolution below one ulp of the impulse never ended).
constexpr double kMinResolution_Ns = 1e-3;
constexpr int kMaxBisections = 64;  // a cap all the same (every loop is bounded)

int Usage(const std::string& msg) {
  std::fprintf(stderr, "push_sweep: %s\n(see push_sweep --help)\n", msg.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<Direction> all = {{"front", {1, 0}}, {"back", {-1, 0}}, {"left", {0, 1}}, {"right", {0, -1}}};
  std::vector<std::string> names = {"front", "back", "left", "right"};
  std::vector<std::string> mass_scales;
  std::string force_comp = "on";
  double max_Ns = 200.0, resolution_Ns = 2.0;
  fw::sim::SimOptions base;
  base.scenario = "stand";
  fw::tools::PushTrial trial;
  CLI::App app{"Finds, per horizontal direction, the largest pelvis push impulse the whole-body standing controller "
               "recovers from (no fall, no step, pelvis back within 2 cm within 3 s), by bisection.",
               "push_sweep"};
  app.add_option("--directions", names, "comma-separated: front, back, left, right")
      ->delimiter(',')
      ->check(CLI::IsMember({"front", "back", "left", "right"}));
  app.add_option("--max", max_Ns, "largest impulse tried, N s")->check(tools_cli::Real(kMinResolution_Ns, kMaxImpulse_Ns));
  app.add_option("--resolution", resolution_Ns, "the bisection stops when the bracket is this narrow, N s")
      ->check(tools_cli::Real(kMinResolution_Ns, kMaxImpulse_Ns));
  app.add_option("--push-duration", trial.push_dur_s, "push duration, s (whole physics steps of 1 ms)")
      ->check(tools_cli::Real(1e-3, 1.0));
  app.add_option("--force-comp", force_comp, "CoM offset / external force compensation")->check(CLI::IsMember({"on", "off"}));
  app.add_option("--mass-scale", mass_scales, "LINK=FACTOR: model mismatch in the plant (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.footer("Exit status: 0 swept, 1 a run could not start or the plant did not get the impulse, 2 bad usage.");
  if (const int rc = tools_cli::Parse(app, argc, argv); rc >= 0) return rc;
  std::vector<Direction> dirs;
  for (const std::string& n : names) {
    for (const Direction& d : all) {
      if (d.name == n) dirs.push_back(d);
    }
  }
  base.force_compensation = force_comp == "on";
  for (const std::string& v : mass_scales) {
    fw::sim::MassScale m;
    std::string error;
    if (!fw::sim::ParseMassScale(v, &m, &error)) return Usage(error);
    base.mass_scales.push_back(m);
  }
  // The plant applies a push over whole physics steps (those whose midpoint lies in the push
  // window): a duration of 0.4 ms applied nothing at all, yet the impulse counted as recovered.
  const double step_s = 1.0 / (base.rate_Hz * base.substeps);
  const double steps = trial.push_dur_s / step_s;
  if (std::abs(steps - std::round(steps)) > 1e-9 * steps) {
    char why[128];
    std::snprintf(why, sizeof(why), "--push-duration %g s is not a whole number of physics steps (%g ms)",
                  trial.push_dur_s, 1e3 * step_s);
    return Usage(why);
  }
  std::printf("push_sweep: scenario stand, push at the pelvis at t = %.1f s for %.3f s, criterion: no fall, "
              "no step (soles < %.0f mm), pelvis back within %.0f mm within %.1f s\n",
              trial.push_t_s, trial.push_dur_s, 1e3 * fw::sim::PushRecoveryMonitor::kStepLimit_m,
              1e3 * fw::sim::PushRecoveryMonitor::kBackWithin_m, fw::sim::PushRecoveryMonitor::kBackBy_s);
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
      if (std::abs(o.applied_impulse_Ns - impulse) > 1e-6 * std::fmax(1.0, impulse)) {
        std::fprintf(stderr, "push_sweep: the plant received %.6g N s of the %.6g N s asked for\n", o.applied_impulse_Ns,
                     impulse);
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
    for (int k = 0; k < kMaxBisections && hi - lo > resolution_Ns; ++k) {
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
