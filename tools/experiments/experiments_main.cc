// experiments_main.cc: `experiments` tool: runs the reduced-model experiments of thesis Fig. 5.1,
// 6.1 and 5.9, writes CSV data and PNG plots, prints one summary line per experiment.
//
//   experiments --out DIR [--plot plot_experiments.py] [--quick] [--only walk_push|basins|flywheel_push]
// Exit status 0 when every experiment run passed (and the plots were written).
#include <sys/stat.h>

#include <cstdio>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>

#include "tools/experiments/experiment_suite.h"

int main(int argc, char** argv) {
  experiments::SuiteOptions o;
  std::string plot;
  std::string only;
  o.out_dir = "build/host/experiments";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc) {
      o.out_dir = argv[++i];
    } else if (!std::strcmp(argv[i], "--plot") && i + 1 < argc) {
      plot = argv[++i];
    } else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) {
      only = argv[++i];
    } else if (!std::strcmp(argv[i], "--quick")) {
      o.basin_phase_points = 6;
      o.basin_dv_points = 11;
    } else {
      std::fprintf(stderr, "usage: %s --out DIR [--plot SCRIPT] [--quick] [--only NAME]\n", argv[0]);
      return 2;
    }
  }
  if (mkdir(o.out_dir.c_str(), 0755) != 0 && errno != EEXIST) {
    std::fprintf(stderr, "experiments: cannot create %s\n", o.out_dir.c_str());
    return 2;
  }
  bool all_pass = true;
  bool csv_ok = true;
  if (only.empty() || only == "walk_push") {
    const experiments::WalkPushResult r = experiments::RunWalkPush({});
    csv_ok = experiments::WriteWalkPushCsv(r, o.out_dir) && csv_ok;
    std::printf("%s\n", experiments::WalkPushSummary(r).c_str());
    all_pass = all_pass && r.pass;
  }
  if (only.empty() || only == "basins") {
    const experiments::BasinSet b = experiments::RunBasins(o);
    csv_ok = experiments::WriteBasinCsv(b, o.out_dir) && csv_ok;
    std::printf("%s\n", experiments::BasinSummary(b, o).c_str());
    all_pass = all_pass && b.pass;
  }
  if (only.empty() || only == "flywheel_push") {
    const experiments::FlywheelSet f = experiments::RunFlywheels(o);
    csv_ok = experiments::WriteFlywheelCsv(f, o.out_dir) && csv_ok;
    std::printf("%s\n", experiments::FlywheelSummary(f, o).c_str());
    all_pass = all_pass && f.pass;
  }
  std::fflush(stdout);
  if (!csv_ok) {
    std::fprintf(stderr, "experiments: writing CSV files into %s failed\n", o.out_dir.c_str());
    return 1;
  }
  if (!plot.empty()) {
    // Debian's interpreter: it has python3-matplotlib (DESIGN.md section 6).
    const std::string cmd = "/usr/bin/python3 '" + plot + "' '" + o.out_dir + "'";
    if (std::system(cmd.c_str()) != 0) {
      std::fprintf(stderr, "experiments: plotting failed (%s)\n", cmd.c_str());
      return 1;
    }
  }
  return all_pass ? 0 : 1;
}
