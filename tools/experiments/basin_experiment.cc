// basin_experiment.cc: warm-up, snapshot, perturb each grid cell, count steps to converge.
#include "tools/experiments/basin_experiment.h"

namespace experiments {

WalkingConfig Section611Config(Gait gait, fw::middle::SteppingStrategy strategy) {
  WalkingConfig c;
  c.gait = gait;
  c.stepping.strategy = strategy;
  c.stepping.region.forward_min_m = -1.0;
  c.stepping.region.forward_max_m = 1.0;
  if (gait == Gait::kForwardX) {
    // 1-D experiment in x: the lateral axis is inert (feet in line, state at rest), so its
    // bounds are opened to +-0.6 m around the stance foot.
    c.stepping.region.lateral_min_m = -0.6;
    c.stepping.region.lateral_max_m = 0.6;
  }
  return c;
}

namespace {

// Ticks until one more touchdown happened (or the sim fell / failed); false if it did not.
bool RunToNextTouchdown(LipmWalkingSim& sim, double limit_s) {
  const std::size_t n = sim.steps().size();
  while (sim.steps().size() == n) {
    if (sim.Tick() != fw::Status::kOk || sim.Fallen() || sim.time_s() > limit_s) return false;
  }
  return true;
}

}  // namespace

BasinStart::BasinStart(const BasinOptions& o)
    : config(Section611Config(o.gait, o.strategy)), warm(config) {
  // Start near the periodic gait's touchdown state (CoM midway between the feet, moving on).
  const fw::Vec4 start = o.gait == Gait::kForwardX ? fw::Vec4(-0.3, 0.0, 1.47, 0.0)
                                                   : fw::Vec4(0.0, 0.0, 0.0, 0.38);
  (void)warm.Start(start);
  for (int k = 0; k < o.warmup_steps; ++k) (void)RunToNextTouchdown(warm, 60.0);
  const std::size_t w = warm.steps().size();
  reference = ShapeOf(warm.steps(), w - 1, o.gait);
  warmup_periodic = w >= 3 && ShapesClose(reference, ShapeOf(warm.steps(), w - 2, o.gait));
}

int RunBasinCell(const BasinStart& start, const BasinOptions& o, double phase_s, double dv_mps) {
  const int axis = o.gait == Gait::kForwardX ? 0 : 1;
  LipmWalkingSim sim(start.warm);
  const double t_push = start.warm.stance().touchdown_s + phase_s;
  (void)sim.RunUntil(t_push);
  fw::Vec2 dv = fw::Vec2::Zero();
  dv(axis) = dv_mps;
  sim.Push(dv);
  const std::size_t first = sim.steps().size();  // steps before the push
  int close_run = 0;
  for (int s = 0; s < o.max_steps; ++s) {
    if (!RunToNextTouchdown(sim, t_push + 2.0 * start.config.stepping.timing_cap_s * o.max_steps)) break;
    const std::size_t idx = sim.steps().size() - 1;
    if (ShapesClose(ShapeOf(sim.steps(), idx, o.gait), start.reference)) {
      ++close_run;
      if (close_run == 2) return static_cast<int>(idx - first) - 1;  // steps until the first periodic one
    } else {
      close_run = 0;
    }
  }
  return -1;
}

BasinMap RunBasin(const BasinOptions& o) {
  BasinMap map;
  const BasinStart start(o);
  map.warmup_periodic = start.warmup_periodic;
  for (int i = 0; i < o.phase_points; ++i) map.phases_s.push_back(start.config.cycle_s * i / o.phase_points);
  for (int j = 0; j < o.dv_points; ++j) {
    map.dvs_mps.push_back(o.dv_points == 1 ? 0.0
                                           : -o.dv_max_mps + 2.0 * o.dv_max_mps * j / (o.dv_points - 1));
  }
  int recovered = 0;
  for (int i = 0; i < o.phase_points; ++i) {
    for (int j = 0; j < o.dv_points; ++j) {
      const int result =
          RunBasinCell(start, o, map.phases_s[static_cast<std::size_t>(i)], map.dvs_mps[static_cast<std::size_t>(j)]);
      map.steps.push_back(result);
      if (result >= 0) ++recovered;
    }
  }
  map.recovered_fraction =
      map.steps.empty() ? 0.0 : static_cast<double>(recovered) / static_cast<double>(map.steps.size());
  return map;
}

}  // namespace experiments
