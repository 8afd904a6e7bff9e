// basin_experiment.h: basins of attraction of the stepping strategies (thesis 6.1.1, Fig. 6.1):
// instantaneous CoM velocity changes over a grid of (time after touchdown, magnitude).
#pragma once

#include <vector>

#include "tools/experiments/lipm_walking_sim.h"

namespace experiments {

struct BasinOptions {
  Gait gait = Gait::kForwardX;
  fw::middle::SteppingStrategy strategy = fw::middle::SteppingStrategy::kPlacementAndTiming;
  int phase_points = 10;      // perturbation times: i * cycle / phase_points after a touchdown
  int dv_points = 21;         // magnitudes: uniform in [-dv_max, dv_max]
  double dv_max_mps = 1.5;
  int warmup_steps = 8;       // steps before the perturbation (the gait is periodic by then)
  int max_steps = 15;         // steps after the perturbation before giving up
};

struct BasinMap {
  std::vector<double> phases_s;
  std::vector<double> dvs_mps;
  // steps[i_phase * dv_points + i_dv]: steps taken after the perturbation until the gait is
  // back on its periodic cycle (two consecutive touchdowns within 1 cm / 2 cm/s / 10 ms of
  // it), or -1 when it fell (CoM more than 1 m from the stance foot) or never converged.
  std::vector<int> steps;
  double recovered_fraction = 0.0;
  bool warmup_periodic = false;  // the unperturbed gait repeated itself before the pushes
};

// Configuration of the 6.1.1 experiment for a gait and strategy: 0.5 s cycle, z = 0.88 m,
// 0.6 m forward steps or 0.34 m lateral, stepping region +-1 m forward and [0.17, 0.6] m
// lateral (lateral unconstrained for the 1-D forward experiment), foot +-0.12 x +-0.04 m.
WalkingConfig Section611Config(Gait gait, fw::middle::SteppingStrategy strategy);
BasinMap RunBasin(const BasinOptions& options);

// The periodic gait every cell of a basin map starts from (RunBasin's warm-up), for running one
// cell alone (tools/sweep/basin_cell_main.cc: a sweep job per cell).
struct BasinStart {
  explicit BasinStart(const BasinOptions& options);
  WalkingConfig config;
  LipmWalkingSim warm;
  StepShape reference;           // the last warm-up step
  bool warmup_periodic = false;
};
// One cell: perturb the warmed-up gait by dv_mps (along the gait's axis) phase_s after its last
// touchdown; the steps until it is periodic again, or -1 (see BasinMap::steps).
int RunBasinCell(const BasinStart& start, const BasinOptions& options, double phase_s, double dv_mps);

}  // namespace experiments
