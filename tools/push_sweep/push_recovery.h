// push_recovery.h: runs one push in the whole-body standing scenario and judges the recovery by
// the criterion (sim::PushRecoveryMonitor, the same judge as `sim --summary-kv`): no
// fall, no step, pelvis back within 2 cm of its pre-push position within 3 s (and staying there
// to the end of the run).
#pragma once

#include <cmath>
#include <string>

#include "sim_host/lockstep_runner.h"
#include "sim_host/sim_options.h"
#include "sim_host/summary_kv.h"

namespace fw::tools {

struct PushOutcome {
  bool ran = false;
  bool recovered = false;
  bool fell = false;             // pelvis below 60 % of its start height
  bool stepped = false;          // a sole moved more than the step limit
  bool fallback = false;         // the controller left whole-body control
  double max_pelvis_dev_m = 0.0;
  double recover_time_s = -1.0;  // time after the push start when the pelvis came back for good
  double max_sole_move_m = 0.0;
  double applied_impulse_Ns = 0.0;  // |sum of F * applied time| the plant received
};

struct PushTrial {
  double impulse_Ns = 30.0;
  Vec2 direction = Vec2(1.0, 0.0);  // world xy, unit
  double push_t_s = 3.0;
  double push_dur_s = 0.1;
  double settle_s = 3.5;            // run time after the push start
};

inline PushOutcome RunPushTrial(const sim::SimOptions& base, const PushTrial& trial, std::string* error) {
  PushOutcome out;
  sim::SimOptions o = base;
  o.duration_s = trial.push_t_s + trial.settle_s;
  o.quiet = true;
  sim::PushSpec p;
  p.t_s = trial.push_t_s;
  p.dur_s = trial.push_dur_s;
  p.body = "pelvis";
  const double f = trial.impulse_Ns / trial.push_dur_s;
  p.force_N = Vec3(f * trial.direction.x(), f * trial.direction.y(), 0.0);
  o.pushes.push_back(p);
  sim::LockstepRunner r;
  if (!r.Init(o, error)) return out;
  out.ran = true;
  sim::PushRecoveryMonitor monitor(r, trial.push_t_s);
  while (!r.finished()) {
    r.Tick();
    monitor.Observe(r);
  }
  out.applied_impulse_Ns = r.stats().push_impulse_Ns.norm();
  out.fell = monitor.fell();
  out.stepped = monitor.stepped();
  out.max_pelvis_dev_m = monitor.max_pelvis_dev_m();
  out.max_sole_move_m = monitor.max_sole_move_m();
  out.recover_time_s = monitor.recover_time_s();
  out.fallback = r.controller().mode() != controller::ControllerMode::kBalance;
  out.recovered = monitor.RecoveredStanding(out.fallback);
  return out;
}

}  // namespace fw::tools
