// flywheel_balance_test.cc: thesis 5.3 on the full robot in the ODE simulation: standing on the
// left foot, a forward pelvis push of 750 N x 0.1 s is recovered with --middle flywheel (the LIPFM
// QP leans the upper body): the planned lean is used and stays within its limit, the free foot
// stays up, and the torso and the CoM return to their posture and place afterwards. (A push that
// falls with --middle off and is recovered with flywheel was not found: both recover up to
// 825 N forward, firmware/behaviour/README.md.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sim_host/lockstep_runner.h"
#include "sim_host/sim_options.h"

namespace fw::sim {
namespace {

struct PushOutcome {
  double pelvis_z_min_m = 1e9;
  double max_planned_lean_rad = 0.0;  // |(roll, pitch)| of the flywheel plan
  double torso_pitch_before_rad = 0.0;
  double max_torso_pitch_change_rad = 0.0;
  double final_torso_pitch_change_rad = 0.0;
  Vec2 final_com_minus_sole = Vec2::Zero();
  double max_free_foot_fz_N = 0.0;  // right foot F/T normal force after the push
  double angle_limit_rad = 0.0;
};

double Pitch(const Mat3& r) { return std::asin(std::fmax(-1.0, std::fmin(1.0, -r(2, 0)))); }

// The one_foot script has lifted the right foot by t = 6.5 s, when the push comes.
bool RunPush(const std::string& middle, double end_s, PushOutcome* out, std::string* error) {
  SimOptions o;
  o.scenario = "one_foot";
  o.duration_s = end_s;
  o.quiet = true;
  o.seed = 3;
  o.walk.middle = middle;
  PushSpec p;
  p.t_s = 6.5;
  p.dur_s = 0.1;
  p.body = "pelvis";
  p.force_N = Vec3(750.0, 0.0, 0.0);
  o.pushes.push_back(p);
  LockstepRunner r;
  if (!r.Init(o, error)) return false;
  const int pelvis = r.robot().root_link();
  const int torso = r.robot().FindLink("utorso");
  const int sole = r.robot().FindLink("l_sole");
  if (torso < 0 || sole < 0) {
    *error = "no utorso / l_sole link";
    return false;
  }
  out->angle_limit_rad = r.controller().config().balance.flywheel.angle_max_sagittal_rad;
  while (!r.finished()) {
    r.FirmwareStep();
    r.PlantStep();
    const double t = r.time_s();
    out->pelvis_z_min_m = std::fmin(out->pelvis_z_min_m, r.world().LinkPose(pelvis).translation().z());
    const double pitch = Pitch(r.world().LinkPose(torso).rotation());
    if (t < p.t_s) out->torso_pitch_before_rad = pitch;
    if (t >= p.t_s) {
      out->max_torso_pitch_change_rad = std::fmax(out->max_torso_pitch_change_rad, std::fabs(pitch - out->torso_pitch_before_rad));
      out->max_planned_lean_rad = std::fmax(out->max_planned_lean_rad, r.controller().balance().flywheel_output().lean_rad.norm());
    }
    if (t >= p.t_s) out->max_free_foot_fz_N = std::fmax(out->max_free_foot_fz_N, r.last_sensors().foot_wrench[1].force_N[2]);
    out->final_torso_pitch_change_rad = pitch - out->torso_pitch_before_rad;
    out->final_com_minus_sole = r.world().CenterOfMass().head<2>() - r.world().LinkPose(sole).translation().head<2>();
  }
  return r.Finish(error);
}

TEST(FlywheelBalance, ForwardPushOnOneFootIsRecoveredWithTheUpperBodyLeanWithinItsLimit) {
  std::string error;
  PushOutcome fly;
  ASSERT_TRUE(RunPush("flywheel", 9.0, &fly, &error)) << error;
  std::printf("[ one foot, 750 N x 0.1 s forward, flywheel ] pelvis min %.2f m, planned lean max %.3f rad (limit %.2f), "
              "torso pitch change max %.3f rad, final %.3f rad, CoM - sole (%.3f, %.3f) m, free foot Fz max %.0f N\n",
              fly.pelvis_z_min_m, fly.max_planned_lean_rad, fly.angle_limit_rad, fly.max_torso_pitch_change_rad,
              fly.final_torso_pitch_change_rad, fly.final_com_minus_sole.x(), fly.final_com_minus_sole.y(),
              fly.max_free_foot_fz_N);
  EXPECT_GT(fly.pelvis_z_min_m, 0.8) << "m: fell";
  EXPECT_LT(fly.max_free_foot_fz_N, 50.0) << "N: the free foot touched down";
  EXPECT_GT(fly.max_planned_lean_rad, 0.1) << "rad: the flywheel was used";
  EXPECT_LE(fly.max_planned_lean_rad, fly.angle_limit_rad + 1e-9);
  EXPECT_GT(fly.max_torso_pitch_change_rad, 0.1) << "rad: the upper body leaned";
  EXPECT_LT(std::fabs(fly.final_torso_pitch_change_rad), 0.05) << "rad: back to the posture";
  EXPECT_LT(fly.final_com_minus_sole.norm(), 0.04) << "m: CoM back over the stance sole";
}

// --middle flywheel is built for stand and one_foot only; other scenarios are refused by name.
TEST(FlywheelBalance, SimOptionIsRefusedWhereItIsNotBuilt) {
  auto parse = [](std::vector<const char*> args, SimOptions* o, std::string* error) {
    args.insert(args.begin(), "sim");
    std::string help;
    return ParseSimArgs(static_cast<int>(args.size()), args.data(), o, error, &help);
  };
  SimOptions o;
  std::string error;
  EXPECT_EQ(parse({"--scenario", "one_foot", "--middle", "flywheel"}, &o, &error), 0) << error;
  EXPECT_EQ(o.walk.middle, "flywheel");
  EXPECT_EQ(parse({"--scenario", "stand", "--middle", "flywheel"}, &o, &error), 0) << error;
  EXPECT_EQ(parse({"--scenario", "stand"}, &o, &error), 0) << error;
  EXPECT_EQ(o.walk.middle, "off");
  for (const char* scenario : {"walk", "squat", "shift", "hold"}) {
    error.clear();
    EXPECT_EQ(parse({"--scenario", scenario, "--middle", "flywheel"}, &o, &error), -1) << scenario;
    EXPECT_NE(error.find("--middle flywheel"), std::string::npos) << error;
    EXPECT_NE(error.find(scenario), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace fw::sim
