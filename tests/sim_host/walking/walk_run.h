// walk_run.h: runs a walking scenario in the lockstep simulation and records what the walking
// tests assert: the walk figures (ground truth), the lowest pelvis height, the controller's
// state at the end, every ID solution checked against its constraints and the firmware half's
// heap allocations. An optional hook runs before each tick (to send commands).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>

#include "sim_host/lockstep_runner.h"
#include "tests/sim_host/balance/balance_run.h"
#include "tests/support/alloc_counter.h"

namespace fw::sim::walk_test {

struct WalkRecord {
  WalkFigures figures;
  RunStats stats;
  controller::ControllerStats controller;
  controller::ControllerMode final_mode = controller::ControllerMode::kUnconfigured;
  walking::WalkMode final_walk_mode = walking::WalkMode::kStanding;
  walking::WalkingStats walking;
  walking::GaitCounters gait;
  walking::HandoffStats planner;
  std::array<Vec3, 2> final_sole{};     // plant soles at the end (world)
  Vec3 final_com = Vec3::Zero();        // plant CoM at the end
  double final_yaw_rad = 0.0;           // plant pelvis heading at the end
  Vec2 world_offset = Vec2::Zero();     // plant xy of the controller's world origin
  std::int64_t checked_solutions = 0;
  std::int64_t constraint_violations = 0;
  std::int64_t firmware_allocations = 0;
  std::int64_t firmware_ticks = 0;
};

using TickHook = std::function<void(LockstepRunner&)>;

inline SimOptions WalkOptions(double duration_s) {
  SimOptions o;
  o.scenario = "walk";
  o.duration_s = duration_s;
  o.quiet = true;
  return o;
}

inline bool RunWalk(const SimOptions& options, WalkRecord* rec, std::string* error, const TickHook& hook = nullptr) {
  LockstepRunner r;
  if (!r.Init(options, error)) return false;
  const int soles[2] = {r.robot().FindLink("l_sole"), r.robot().FindLink("r_sole")};
  rec->world_offset = 0.5 * (r.world().LinkPose(soles[0]).translation().head<2>() +
                             r.world().LinkPose(soles[1]).translation().head<2>());
  while (!r.finished()) {
    if (hook) hook(r);
    const std::int64_t before = test_support::TotalAllocations();
    r.FirmwareStep();
    rec->firmware_allocations += test_support::TotalAllocations() - before;
    ++rec->firmware_ticks;
    r.PlantStep();
    const controller::Controller& c = r.controller();
    if (c.mode() == controller::ControllerMode::kBalance && c.id_output().status == Status::kOk) {
      ++rec->checked_solutions;
      (void)balance_test::ConstraintMargin(c.id_output(), c.config().id, 1e-6, &rec->constraint_violations);
    }
  }
  rec->figures = r.walk() != nullptr ? r.walk()->figures() : WalkFigures{};
  rec->stats = r.stats();
  rec->controller = r.controller().stats();
  rec->final_mode = r.controller().mode();
  rec->final_walk_mode = r.controller().walking().mode();
  rec->walking = r.controller().walking().stats();
  rec->gait = r.controller().walking().gait().counters();
  rec->planner = r.controller().walking().planner().stats();
  for (int f = 0; f < 2; ++f) rec->final_sole[static_cast<std::size_t>(f)] = r.world().LinkPose(soles[f]).translation();
  rec->final_com = r.world().CenterOfMass();
  const Mat3 rp = r.world().LinkPose(r.robot().root_link()).linear();
  rec->final_yaw_rad = std::atan2(rp(1, 0), rp(0, 0));
  return r.Finish(error);
}

// The common outcome of a walk that should succeed: no fall, the whole-body controller ran to
// the end without QP failures or fallback, every solution kept its constraints, no deadline
// misses, no heap in the firmware.
inline void ExpectHealthyWalk(const WalkRecord& rec) {
  EXPECT_FALSE(rec.figures.fell);
  EXPECT_GT(rec.stats.pelvis_z_min_m, 0.7) << "m";
  EXPECT_EQ(rec.final_mode, controller::ControllerMode::kBalance);
  EXPECT_EQ(rec.controller.qp_failure_ticks, 0u);
  EXPECT_EQ(rec.controller.fallbacks, 0u);
  EXPECT_EQ(rec.constraint_violations, 0);
  EXPECT_EQ(rec.planner.missed, 0u);
  EXPECT_EQ(rec.planner.failed, 0u);
  EXPECT_EQ(rec.gait.missed_touchdowns, 0u);
  EXPECT_EQ(rec.firmware_allocations, 0) << "over " << rec.firmware_ticks << " ticks";
}

// A pushed walk that recovered: healthy, still walking at 9 s, with the 7 steps of the unpushed
// walk by then and no safety pause.
inline void ExpectWalksOnAfterPush(const WalkRecord& rec) {
  ExpectHealthyWalk(rec);
  EXPECT_EQ(rec.final_walk_mode, walking::WalkMode::kWalking) << "walks on after the push";
  EXPECT_GE(rec.figures.steps, 7u) << "steps by 9 s (7 without a push)";
  EXPECT_EQ(rec.figures.pauses, 0u);
}

inline void PrintFigures(const char* name, const WalkRecord& rec) {
  const WalkFigures& f = rec.figures;
  std::printf("[ %s ] %.2f m at %.3f m/s, %u steps, placement max %.1f mm, CoM RMS %.1f mm, drift %.1f mm (%.2f %%), "
              "pauses %u, early %u, late %u\n",
              name, f.distance_m, f.average_speed_mps, f.steps, 1e3 * f.max_placement_error_m, 1e3 * f.com_tracking_rms_m,
              1e3 * f.estimator_drift_m, f.distance_m > 0 ? 100.0 * f.estimator_drift_m / f.distance_m : 0.0, f.pauses,
              f.early, f.late);
}

}  // namespace fw::sim::walk_test
