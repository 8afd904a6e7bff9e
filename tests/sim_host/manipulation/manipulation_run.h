// manipulation_run.h: runs a manipulation scenario in the lockstep simulation and records what
// the scenario tests assert (ground truth: palms, CoM against the support, falls; the firmware
// half's allocations; the IK's state), with an optional hook that sends commands between ticks.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>

#include "sim_host/lockstep_runner.h"
#include "tests/support/alloc_counter.h"

namespace fw::sim::manipulation_test {

struct Record {
  ManipulationRunStats m;
  RunStats stats;
  controller::ControllerStats controller;
  controller::ControllerMode final_mode = controller::ControllerMode::kUnconfigured;
  std::int64_t firmware_allocations = 0;
  double min_ik_pair_distance_m = 1e9;     // over every tick (the IK's state)
  double max_com_outside_support_m = -1e9;  // plant CoM beyond the feet's bounding box (m; < 0: inside)
  std::array<Vec3, 2> final_palm{{Vec3::Zero(), Vec3::Zero()}};
  Vec<RobotModel::kNq> final_q = Vec<RobotModel::kNq>::Zero();
  bool fell = false;
};

// Runs to the end; on_tick(runner) is called before every tick (commands, probes).
inline bool RunManipulation(const SimOptions& options, Record* rec, std::string* error,
                const std::function<void(LockstepRunner*)>& on_tick = {}) {
  LockstepRunner r;
  if (!r.Init(options, error)) return false;
  const RobotDescription& robot = r.robot();
  const int soles[2] = {robot.FindLink("l_sole"), robot.FindLink("r_sole")};
  const int palms[2] = {robot.FindLink("l_palm"), robot.FindLink("r_palm")};
  while (!r.finished()) {
    if (on_tick) on_tick(&r);
    const std::int64_t before = test_support::TotalAllocations();
    r.FirmwareStep();
    rec->firmware_allocations += test_support::TotalAllocations() - before;
    r.PlantStep();
    const controller::Controller& c = r.controller();
    if (c.manipulation().started()) {
      rec->min_ik_pair_distance_m = std::fmin(rec->min_ik_pair_distance_m, c.manipulation().ik_output().min_pair_distance_m);
    }
    // CoM over the feet's bounding box (the feet are level and aligned with x; half sizes of
    // the model's contact corners 0.13 x 0.067 m).
    const Vec3 com = r.world().CenterOfMass();
    double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
    for (int f = 0; f < 2; ++f) {
      const Vec3 s = r.world().LinkPose(soles[f]).translation();
      xmin = std::fmin(xmin, s.x() - 0.13);
      xmax = std::fmax(xmax, s.x() + 0.13);
      ymin = std::fmin(ymin, s.y() - 0.067);
      ymax = std::fmax(ymax, s.y() + 0.067);
    }
    const double out = std::fmax(std::fmax(xmin - com.x(), com.x() - xmax), std::fmax(ymin - com.y(), com.y() - ymax));
    rec->max_com_outside_support_m = std::fmax(rec->max_com_outside_support_m, out);
  }
  rec->m = r.manipulation_scenario() != nullptr ? r.manipulation_scenario()->stats() : ManipulationRunStats{};
  rec->stats = r.stats();
  rec->controller = r.controller().stats();
  rec->final_mode = r.controller().mode();
  for (int h = 0; h < 2; ++h) rec->final_palm[static_cast<std::size_t>(h)] = r.world().LinkPose(palms[h]).translation();
  rec->final_q = r.TrueConfiguration();
  rec->fell = rec->stats.pelvis_z_min_m < 0.5 * rec->stats.pelvis_z_start_m;
  return r.Finish(error);
}

}  // namespace fw::sim::manipulation_test
