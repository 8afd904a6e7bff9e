// model_error_sim_test.cc: the generalised modelling-error force (thesis 6.2.3, Eq. 6.4) on the
// simulated robot standing: against simulation ground truth (an error-free plant gives ~0, a
// known sensor offset or added mass is estimated as itself) and the thesis's Fig. 6.3
// experiment (plant hands 3.5 kg off the model, left knee +10 N m on the command and -10 N m on
// the sensor; the compensation enabled mid-run brings the pose back to the error-free run's).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>
#include <string>
#include <vector>

#include "sim_host/lockstep_runner.h"
#include "tests/support/alloc_counter.h"

namespace fw::sim {
namespace {

constexpr double kG = 9.81;
constexpr double kHandMassKg = 1.75;  // per hand: 3.5 kg in all, as in the thesis

// Means over a window of what the tests assert.
struct Window {
  double me_fz_world_N = 0.0;   // tau_err's base force, world z
  double me_fxy_world_N = 0.0;  // its horizontal magnitude
  double knee_l_Nm = 0.0, knee_r_Nm = 0.0;
  double max_joint_abs_Nm = 0.0;  // largest |mean tau_err| over the joints
  double pelvis_roll_rad = 0.0;   // plant ground truth
  double knee_l_rad = 0.0, knee_r_rad = 0.0;
  int n = 0;
};

struct StandRun {
  Window before, after;  // [5, 7) s and [11, 13) s
  bool healthy_before = false;
  std::int64_t firmware_allocations = 0;
  bool standing = false;
};

double Roll(const Mat3& r) { return std::atan2(r(2, 1), r(2, 2)); }

// Stand 13 s with --force-comp off (the 3.7 compensation explains part of the same error) and the
// Eq. 6.4 estimate on from the hand-over, applied (ramped in over 1 s) from 7.2 s.
StandRun Stand(const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"sim", "--scenario", "stand", "--duration", "13", "--force-comp", "off",
                                   "--model-error-comp", "on", "--model-error-comp-start", "7.2", "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  SimOptions o;
  std::string error, help;
  StandRun run;
  EXPECT_EQ(ParseSimArgs(static_cast<int>(argv.size()), argv.data(), &o, &error, &help), 0) << error;
  LockstepRunner r;
  EXPECT_TRUE(r.Init(o, &error)) << error;
  if (!error.empty()) return run;
  using Model = RobotModel;
  const int kl = model::FindJoint<Model>("l_leg_kny"), kr = model::FindJoint<Model>("r_leg_kny");
  const int pl = r.robot().FindJoint("l_leg_kny"), pr = r.robot().FindJoint("r_leg_kny");
  const int pelvis = r.robot().root_link();
  Vec<Model::kNumJoints> joint_sum = Vec<Model::kNumJoints>::Zero();
  Vec<Model::kNumJoints> joint_sum_after = Vec<Model::kNumJoints>::Zero();
  while (!r.finished()) {
    const std::int64_t before = test_support::TotalAllocations();
    r.FirmwareStep();
    run.firmware_allocations += test_support::TotalAllocations() - before;
    r.PlantStep();
    const double t = r.time_s();
    const bool in_before = t >= 5.0 && t < 7.0, in_after = t >= 11.0 && t < 13.0;
    if (!in_before && !in_after) continue;
    const controller::Controller& c = r.controller();
    const estimation::ModelErrorForceEstimator& me = c.model_error();
    Window& w = in_before ? run.before : run.after;
    const Vec3 f = c.estimate().base_rot_world * me.tau_err().head<3>();
    w.me_fz_world_N += f.z();
    w.me_fxy_world_N += f.head<2>().norm();
    w.knee_l_Nm += me.tau_err()[6 + kl];
    w.knee_r_Nm += me.tau_err()[6 + kr];
    (in_before ? joint_sum : joint_sum_after) += me.tau_err().tail<Model::kNumJoints>();
    w.pelvis_roll_rad += Roll(r.world().LinkPose(pelvis).linear());
    w.knee_l_rad += r.world().JointPosition(pl);
    w.knee_r_rad += r.world().JointPosition(pr);
    ++w.n;
    if (in_before) run.healthy_before = me.healthy();
  }
  for (Window* w : {&run.before, &run.after}) {
    const double n = w->n > 0 ? w->n : 1.0;
    for (double* x : {&w->me_fz_world_N, &w->me_fxy_world_N, &w->knee_l_Nm, &w->knee_r_Nm, &w->pelvis_roll_rad,
                      &w->knee_l_rad, &w->knee_r_rad}) {
      *x /= n;
    }
  }
  run.before.max_joint_abs_Nm = joint_sum.cwiseAbs().maxCoeff() / std::fmax(1, run.before.n);
  run.after.max_joint_abs_Nm = joint_sum_after.cwiseAbs().maxCoeff() / std::fmax(1, run.after.n);
  run.standing = r.controller().mode() == controller::ControllerMode::kBalance && r.stats().pelvis_z_min_m > 0.8;
  EXPECT_TRUE(r.Finish(&error)) << error;
  return run;
}

const std::vector<std::string> kFig63Errors = {
    "--mass-add", "l_hand=1.75", "--mass-add", "r_hand=1.75", "--torque-offset", "l_leg_kny=10",
    "--torque-sensor-offset", "l_leg_kny=-10"};

class ModelErrorSim : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    clean_ = new StandRun(Stand({}));
    fig63_ = new StandRun(Stand(kFig63Errors));
    for (const auto& [name, r] : {std::pair<const char*, const StandRun*>{"error-free", clean_}, {"fig6.3", fig63_}}) {
      for (const auto& [when, w] : {std::pair<const char*, const Window*>{"before", &r->before}, {"after", &r->after}}) {
        std::printf("%s %s: tau_err z %.2f N, xy %.2f N, knees l %.2f r %.2f N m, max joint %.2f N m; roll %.3f deg, "
                    "knees %.4f %.4f rad\n",
                    name, when, w->me_fz_world_N, w->me_fxy_world_N, w->knee_l_Nm, w->knee_r_Nm, w->max_joint_abs_Nm,
                    w->pelvis_roll_rad * 180.0 / M_PI, w->knee_l_rad, w->knee_r_rad);
      }
    }
  }
  static void TearDownTestSuite() {
    delete clean_;
    delete fig63_;
  }
  static StandRun* clean_;
  static StandRun* fig63_;
};
StandRun* ModelErrorSim::clean_ = nullptr;
StandRun* ModelErrorSim::fig63_ = nullptr;

// Error-free plant (default devices: sensor noise, friction, the plant's 0.01 kg m^2 inertia
// floor): the filtered residual is ~0. Measured: z 0.1 N, horizontal 0.7 N, largest joint 2.8 N m
// (l_leg_aky, with the knees at ~1 N m; the plant's inertia floor and ODE's soft contacts).
TEST_F(ModelErrorSim, ErrorFreePlantGivesASmallResidual) {
  const StandRun& c = *clean_;
  ASSERT_TRUE(c.standing);
  EXPECT_TRUE(c.healthy_before);
  EXPECT_LT(std::fabs(c.before.me_fz_world_N), 2.0);
  EXPECT_LT(c.before.me_fxy_world_N, 4.0);
  EXPECT_LT(c.before.max_joint_abs_Nm, 5.0);
  EXPECT_LT(std::fabs(c.before.knee_l_Nm - c.before.knee_r_Nm), 1.0);
  EXPECT_EQ(c.firmware_allocations, 0);
}

// Thesis Fig. 6.3 (g): the z entry matches the weight difference (3.5 kg x 9.81 = 34.3 N; the
// plant is heavier here, so r is positive: h' = h + tau_err adds the missing weight) and the
// left knee's entry is ~10 N m below the right's (the sensor reads 10 N m less than the joint
// gets). Measured: 34.4 N, -10.0 N m.
TEST_F(ModelErrorSim, Fig63EstimateMatchesTheInjectedErrors) {
  const StandRun& f = *fig63_;
  ASSERT_TRUE(f.standing);
  EXPECT_TRUE(f.healthy_before);
  const double weight_N = 2.0 * kHandMassKg * kG;
  EXPECT_NEAR(f.before.me_fz_world_N, weight_N, 2.5);
  EXPECT_NEAR(f.before.knee_l_Nm - f.before.knee_r_Nm, -10.0, 1.5);
  // Ground truth relative to the error-free run: the knee entry moves by the sensor offset.
  EXPECT_NEAR(f.before.knee_l_Nm - clean_->before.knee_l_Nm, -10.0, 2.0);
  EXPECT_NEAR(f.after.me_fz_world_N, weight_N, 2.5) << "the estimate stays while applied";
  EXPECT_EQ(f.firmware_allocations, 0);
}

// Thesis Fig. 6.3 (a-f): before 7.2 s the errors bend the left knee and roll the pelvis; with
// tau_err applied the pose returns to the error-free run's with the same compensation.
// Measured: roll -1.95 deg before, -0.27 after (error-free -0.18); knees +0.13 / +0.09 rad
// before, within 0.01 rad after.
TEST_F(ModelErrorSim, Fig63PoseReturnsToNominalOnceEnabled) {
  const StandRun& f = *fig63_;
  const StandRun& c = *clean_;
  const double roll_before = std::fabs(f.before.pelvis_roll_rad - c.before.pelvis_roll_rad);
  const double roll_after = std::fabs(f.after.pelvis_roll_rad - c.after.pelvis_roll_rad);
  const double knee_before = std::fabs(f.before.knee_l_rad - c.before.knee_l_rad);
  const double knee_after = std::fabs(f.after.knee_l_rad - c.after.knee_l_rad);
  const double knee_r_after = std::fabs(f.after.knee_r_rad - c.after.knee_r_rad);
  EXPECT_GT(roll_before, 0.015) << "the error is visible (rad)";
  EXPECT_GT(knee_before, 0.06);
  EXPECT_LT(roll_after, 0.005) << "0.3 deg";
  EXPECT_LT(knee_after, 0.02);
  EXPECT_LT(knee_r_after, 0.02);
  EXPECT_LT(roll_after, 0.25 * roll_before);
  EXPECT_LT(knee_after, 0.25 * knee_before);
}

}  // namespace
}  // namespace fw::sim
