// push_recovery.h: runs one push in the whole-body standing scenario and judges the recovery by
// the criterion: no fall, no step, pelvis back within 2 cm of its pre-push position
// within 3 s (and staying there to the end of the run).
#pragma once

#include <cmath>
#include <string>

#include "sim_host/lockstep_runner.h"
#include "sim_host/sim_options.h"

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
  double back_within_m = 0.02;
  double back_by_s = 3.0;
  double step_limit_m = 0.01;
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
  const int pelvis = r.robot().root_link();
  const int soles[2] = {r.robot().FindLink("l_sole"), r.robot().FindLink("r_sole")};
  Vec2 pelvis0 = Vec2::Zero();
  Vec3 sole0[2] = {Vec3::Zero(), Vec3::Zero()};
  const double z0 = r.world().LinkPose(pelvis).translation().z();
  double back_since = -1.0;
  while (!r.finished()) {
    r.Tick();
    const double t = r.time_s();
    const Vec3 pp = r.world().LinkPose(pelvis).translation();
    if (t < trial.push_t_s - 1e-9) {
      pelvis0 = pp.head<2>();
      for (int f2 = 0; f2 < 2; ++f2) sole0[f2] = r.world().LinkPose(soles[f2]).translation();
      continue;
    }
    const double d = (pp.head<2>() - pelvis0).norm();
    out.max_pelvis_dev_m = std::fmax(out.max_pelvis_dev_m, d);
    for (int f2 = 0; f2 < 2; ++f2) {
      out.max_sole_move_m = std::fmax(out.max_sole_move_m, (r.world().LinkPose(soles[f2]).translation() - sole0[f2]).norm());
    }
    if (pp.z() < 0.6 * z0) out.fell = true;
    if (d > trial.back_within_m) {
      back_since = -1.0;
    } else if (back_since < 0.0) {
      back_since = t;
    }
  }
  out.applied_impulse_Ns = r.stats().push_impulse_Ns.norm();
  out.stepped = out.max_sole_move_m > trial.step_limit_m;
  out.fallback = r.controller().mode() != controller::ControllerMode::kBalance;
  out.recover_time_s = back_since >= 0.0 ? back_since - trial.push_t_s : -1.0;
  out.recovered = !out.fell && !out.stepped && !out.fallback && back_since >= 0.0 &&
                  out.recover_time_s <= trial.back_by_s;
  return out;
}

}  // namespace fw::tools
