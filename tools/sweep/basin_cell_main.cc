// basin_cell_main.cc: `basin-cell`, one cell of the basin-of-attraction experiment (thesis 6.1.1,
// Fig. 6.1; tools/experiments/basin_experiment.h) as a sweep job: the warmed-up LIPM gait
// perturbed by a CoM velocity change, and the steps it takes to be periodic again.
//
//   build/host/bin/basin-cell --gait x|y --strategy placement|timing|both --phase S --dv MPS
// Prints "basin-kv: gait=x strategy=both phase_s=S dv_mps=V steps=N recovered=0|1
// warmup_periodic=0|1" (steps -1: fell or never periodic again). Exit status 0, 2 bad usage.
#include <cstdio>
#include <string>

#include "tools/cli/cli_options.h"
#include "tools/experiments/basin_experiment.h"

int main(int argc, char** argv) {
  std::string gait = "x", strategy = "both";
  double phase_s = 0.0, dv_mps = 0.0;
  CLI::App app{"One cell of the basin-of-attraction experiment (thesis Fig. 6.1) as a sweep job.", "basin-cell"};
  app.add_option("--gait", gait, "x: forward walking, y: walking in place, pushed sideways")
      ->check(CLI::IsMember({"x", "y"}));
  app.add_option("--strategy", strategy, "placement, timing or both (the stepping strategies of 6.1.1)")
      ->check(CLI::IsMember({"placement", "timing", "both"}));
  // The 6.1.1 gait has a 0.5 s cycle; the experiment perturbs within one cycle after a touchdown.
  app.add_option("--phase", phase_s, "time after the last warm-up touchdown, s")->required()->check(tools_cli::Real(0.0, 0.5));
  app.add_option("--dv", dv_mps, "CoM velocity change along the gait's axis, m/s")->required()->check(tools_cli::Real(-10.0, 10.0));
  if (const int rc = tools_cli::Parse(app, argc, argv); rc >= 0) return rc;
  experiments::BasinOptions o;
  o.gait = gait == "x" ? experiments::Gait::kForwardX : experiments::Gait::kInPlaceY;
  o.strategy = strategy == "placement" ? fw::middle::SteppingStrategy::kPlacementOnly
               : strategy == "timing"  ? fw::middle::SteppingStrategy::kTimingOnly
                                       : fw::middle::SteppingStrategy::kPlacementAndTiming;
  const experiments::BasinStart start(o);
  const int steps = experiments::RunBasinCell(start, o, phase_s, dv_mps);
  std::printf("basin-kv: gait=%s strategy=%s phase_s=%.17g dv_mps=%.17g steps=%d recovered=%d warmup_periodic=%d\n",
              gait.c_str(), strategy.c_str(), phase_s, dv_mps, steps, steps >= 0 ? 1 : 0, start.warmup_periodic ? 1 : 0);
  return 0;
}
