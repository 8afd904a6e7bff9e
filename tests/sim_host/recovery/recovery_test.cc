// recovery_test.cc: recovery steps while standing on the full robot in the ODE simulation
// (issue 15 item 4; firmware/walking/recovery_step.h, firmware/controller/recovery_handover.cc):
// a push that the in-place balance cannot absorb is stepped out of and the robot stands again;
// a small push is absorbed in place without a step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "sim_host/lockstep_runner.h"
#include "tests/support/alloc_counter.h"

namespace fw::sim {
namespace {

struct Outcome {
  bool fell = false;
  double pelvis_z_min_m = 10.0;
  double max_sole_move_m = 0.0;      // largest sole displacement from before the push
  double final_com_speed_mps = 1e9;  // plant CoM speed at the end
  double final_fz_N[2] = {0.0, 0.0}; // measured sole forces at the end
  controller::ControllerMode final_mode = controller::ControllerMode::kUnconfigured;
  std::string final_behaviour;
  controller::RecoveryStats recovery;
  std::uint32_t steps = 0;           // walking touchdowns
  std::int64_t firmware_allocations = 0;
};

// A 0.1 s push of impulse_Ns along x (N s, signed) at the pelvis at t = 3 s, run to 7.5 s.
Outcome RunPush(const std::string& middle, double impulse_x_Ns) {
  SimOptions o;
  o.scenario = "stand";
  o.duration_s = 7.5;
  o.quiet = true;
  o.walk.middle = middle;
  PushSpec p;
  p.t_s = 3.0;
  p.dur_s = 0.1;
  p.body = "pelvis";
  p.force_N = Vec3(impulse_x_Ns / p.dur_s, 0.0, 0.0);
  o.pushes.push_back(p);
  Outcome out;
  LockstepRunner r;
  std::string error;
  EXPECT_TRUE(r.Init(o, &error)) << error;
  if (!error.empty()) return out;
  const int pelvis = r.robot().root_link();
  const int soles[2] = {r.robot().FindLink("l_sole"), r.robot().FindLink("r_sole")};
  Vec3 before[2] = {Vec3::Zero(), Vec3::Zero()};
  Vec3 com_prev = Vec3::Zero();
  while (!r.finished()) {
    const std::int64_t a = test_support::TotalAllocations();
    r.FirmwareStep();
    out.firmware_allocations += test_support::TotalAllocations() - a;
    r.PlantStep();
    const double t = r.time_s();
    out.pelvis_z_min_m = std::fmin(out.pelvis_z_min_m, r.world().LinkPose(pelvis).translation().z());
    for (int f = 0; f < 2; ++f) {
      const Vec3 s = r.world().LinkPose(soles[f]).translation();
      if (t < p.t_s) before[f] = s;
      else out.max_sole_move_m = std::fmax(out.max_sole_move_m, (s - before[f]).norm());
    }
    const Vec3 com = r.world().CenterOfMass();
    out.final_com_speed_mps = (com - com_prev).norm() * o.rate_Hz;
    com_prev = com;
  }
  const controller::Controller& c = r.controller();
  out.fell = out.pelvis_z_min_m < 0.6;
  for (int f = 0; f < 2; ++f) out.final_fz_N[f] = r.last_sensors().foot_wrench[static_cast<std::size_t>(f)].force_N[2];
  out.final_mode = c.mode();
  out.final_behaviour = c.active_behaviour().name();
  out.recovery = c.recovery_stats();
  out.steps = c.walking().gait().counters().steps;
  std::printf("[ %s %+.0f N s ] pelvis min %.3f m, soles moved up to %.3f m, %u triggers, %u recoveries, %u steps, "
              "end: %s / %s, CoM speed %.3f m/s, Fz %.0f / %.0f N\n",
              middle.c_str(), impulse_x_Ns, out.pelvis_z_min_m, out.max_sole_move_m, out.recovery.triggers,
              out.recovery.started, out.steps, controller::ControllerModeName(out.final_mode),
              out.final_behaviour.c_str(), out.final_com_speed_mps, out.final_fz_N[0], out.final_fz_N[1]);
  return out;
}

// 100 N s forward: the in-place balance falls (its limit is 70-80 N s, README); with recovery
// steps the robot steps (at least one sole moves 15 cm), hands back to the standing balance and
// stands still on both feet.
TEST(Recovery, StepsOutOfAPushThatFallsInPlaceAndStandsAgain) {
  const Outcome off = RunPush("off", 100.0);
  EXPECT_TRUE(off.fell);
  EXPECT_EQ(off.recovery.triggers, 0u);
  const Outcome on = RunPush("placement", 100.0);
  EXPECT_FALSE(on.fell) << "pelvis min " << on.pelvis_z_min_m << " m";
  EXPECT_EQ(on.recovery.started, 1u);
  EXPECT_EQ(on.recovery.failures, 0u);
  EXPECT_EQ(on.recovery.completed, 1u);
  EXPECT_GE(on.steps, 2u);
  EXPECT_GT(on.max_sole_move_m, 0.15) << "m: a real step";
  EXPECT_EQ(on.final_mode, controller::ControllerMode::kBalance);
  EXPECT_EQ(on.final_behaviour, "stand");
  EXPECT_LT(on.final_com_speed_mps, 0.05) << "m/s: standing still";
  constexpr double kMg = 174.31 * 9.81;
  for (double fz : on.final_fz_N) EXPECT_GT(fz, 0.2 * kMg) << "N: both feet down";
  EXPECT_EQ(on.firmware_allocations, 0);
}

// 40 N s forward is absorbed in place: the trigger never fires and no sole moves.
TEST(Recovery, SmallPushIsAbsorbedWithoutAStep) {
  const Outcome on = RunPush("placement", 40.0);
  EXPECT_FALSE(on.fell);
  EXPECT_EQ(on.recovery.triggers, 0u);
  EXPECT_EQ(on.steps, 0u);
  EXPECT_LT(on.max_sole_move_m, 0.01) << "m";
  EXPECT_GT(on.recovery.max_excursion_m, -0.12) << "m: the trigger was evaluated and the push seen";
  EXPECT_LT(on.recovery.max_excursion_m, -0.03) << "m: below the trigger threshold (measured -0.056 m)";
  EXPECT_EQ(on.final_behaviour, "stand");
}

}  // namespace
}  // namespace fw::sim
