// delay_comp_sim_test.cc: fixed-delay compensation (thesis 6.2.4) on the simulated robot: the
// predictor, given the plant's true state and the commands sent, reproduces the plant's state T
// ticks ahead; standing with a command latency, compensation on is measurably better than off;
// the sim options refuse bad values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <deque>
#include <string>
#include <vector>

#include "firmware/estimation/delay_predictor.h"
#include "sim_host/lockstep_runner.h"

namespace fw::sim {
namespace {

constexpr int kNq = RobotModel::kNq;
constexpr int kNv = RobotModel::kNv;
constexpr int kNj = RobotModel::kNumJoints;

bool Parse(const std::vector<std::string>& args, SimOptions* o, std::string* error) {
  std::vector<const char*> argv = {"sim"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  std::string help;
  return ParseSimArgs(static_cast<int>(argv.size()), argv.data(), o, error, &help) == 0;
}

// The plant's velocity in the model's convention (base linear and angular in base axes, joints).
Vec<kNv> TrueVelocity(const LockstepRunner& r, int pelvis) {
  Vec<kNv> v;
  const Mat3 rot = r.world().LinkPose(pelvis).linear();
  v.head<3>() = rot.transpose() * r.world().LinkOriginVelocity(pelvis);
  v.segment<3>(3) = rot.transpose() * r.world().LinkAngularVelocity(pelvis);
  for (std::size_t i = 0; i < r.num_joints(); ++i) v(6 + static_cast<int>(i)) = r.world().JointVelocity(r.plant_joint(i));
  return v;
}

struct Accuracy {
  double joint_qd_rms = 0.0, joint_qd_hold_rms = 0.0;    // rad/s: predicted, and "no prediction"
  double pelvis_vel_rms = 0.0, pelvis_vel_hold_rms = 0.0; // m/s (base axes)
  double joint_q_max = 0.0;                               // rad
  double joint_q_rms = 0.0, joint_q_hold_rms = 0.0;       // rad
  double pelvis_pos_rms = 0.0, pelvis_pos_hold_rms = 0.0; // m
  int n = 0;
  std::uint64_t fallbacks = 0;
};

// Stands with --latency-ticks T; from 2 s to 3.5 s (a 0.1 s, 300 N push at 2.5 s excites it) a
// predictor of its own, fed the true state after each tick and the command frame just sent,
// predicts T ticks ahead; each prediction is compared with the plant T ticks later.
Accuracy PredictOnTheSide(int ticks, const std::vector<std::string>& extra = {}) {
  Accuracy acc;
  SimOptions o;
  std::string error;
  std::vector<std::string> args = {"--scenario", "stand", "--duration", "3.5", "--quiet", "--latency-ticks", std::to_string(ticks),
                     "--delay-comp", "on", "--push", "t=2.5,body=pelvis,fx=300,fy=150,fz=0,dur=0.1"};
  args.insert(args.end(), extra.begin(), extra.end());
  EXPECT_TRUE(Parse(args, &o, &error)) << error;
  LockstepRunner r;
  EXPECT_TRUE(r.Init(o, &error)) << error;
  if (!error.empty()) return acc;
  estimation::DelayPredictorConfig pc;
  EXPECT_EQ(estimation::MakeDefaultDelayPredictorConfig(&pc), Status::kOk);
  pc.delay_ticks = ticks;
  static estimation::DelayPredictor predictor;
  EXPECT_EQ(predictor.Configure(pc), Status::kOk);
  const int pelvis = r.robot().FindLink("pelvis");
  EXPECT_GE(pelvis, 0);
  struct Pending {
    Vec<kNq> q, q_now;
    Vec<kNv> v, v_now;
  };
  std::deque<Pending> pending;
  double sq_qd = 0.0, sq_qd_hold = 0.0, sq_pv = 0.0, sq_pv_hold = 0.0;
  double sq_q = 0.0, sq_q_hold = 0.0, sq_pp = 0.0, sq_pp_hold = 0.0;
  while (!r.finished()) {
    r.Tick();
    predictor.Record(r.last_commands());
    if (r.time_s() < 2.0) continue;
    const Vec<kNq> q = r.TrueConfiguration();
    const Vec<kNv> v = TrueVelocity(r, pelvis);
    if (pending.size() == static_cast<std::size_t>(ticks)) {
      const Pending& p = pending.front();
      sq_qd += (p.v.tail<kNj>() - v.tail<kNj>()).squaredNorm() / kNj;
      sq_qd_hold += (p.v_now.tail<kNj>() - v.tail<kNj>()).squaredNorm() / kNj;
      sq_pv += (p.v.head<3>() - v.head<3>()).squaredNorm();
      sq_pv_hold += (p.v_now.head<3>() - v.head<3>()).squaredNorm();
      sq_q += (p.q.tail<kNj>() - q.tail<kNj>()).squaredNorm() / kNj;
      sq_q_hold += (p.q_now.tail<kNj>() - q.tail<kNj>()).squaredNorm() / kNj;
      sq_pp += (p.q.head<3>() - q.head<3>()).squaredNorm();
      sq_pp_hold += (p.q_now.head<3>() - q.head<3>()).squaredNorm();
      acc.joint_q_max = std::fmax(acc.joint_q_max, (p.q.tail<kNj>() - q.tail<kNj>()).cwiseAbs().maxCoeff());
      ++acc.n;
      pending.pop_front();
    }
    Pending p;
    p.v_now = v;
    p.q_now = q;
    EXPECT_EQ(predictor.PredictState(q, v, estimation::ContactState::kDouble, &p.q, &p.v), Status::kOk);
    pending.push_back(p);
  }
  acc.joint_qd_rms = std::sqrt(sq_qd / acc.n);
  acc.joint_q_rms = std::sqrt(sq_q / acc.n);
  acc.joint_q_hold_rms = std::sqrt(sq_q_hold / acc.n);
  acc.pelvis_pos_rms = std::sqrt(sq_pp / acc.n);
  acc.pelvis_pos_hold_rms = std::sqrt(sq_pp_hold / acc.n);
  acc.joint_qd_hold_rms = std::sqrt(sq_qd_hold / acc.n);
  acc.pelvis_vel_rms = std::sqrt(sq_pv / acc.n);
  acc.pelvis_vel_hold_rms = std::sqrt(sq_pv_hold / acc.n);
  acc.fallbacks = predictor.stats().fallbacks;
  return acc;
}

// Measured (T = 2, 1499 predictions): pelvis position RMS error 1.1e-5 m (holding the state:
// 1.7e-4 m), joint angles 1.0e-4 rad (2.5e-4); velocities are not predicted better than holding
// them (joint rates 0.059 vs 0.046 rad/s, pelvis 6.7 vs 5.4 mm/s): tick-to-tick jitter of ODE's
// iterative solver on the soft contacts, and the plant's 0.01 kg m^2 inertia floor on the light
// wrist links (the model's wrists accelerate faster), which the firmware cannot know.
TEST(DelayCompSim, PredictorReproducesThePlantStateTTicksAheadFromTheTrueState) {
  const Accuracy a = PredictOnTheSide(2);
  std::printf("T = 2: joint rate RMS error %.4f rad/s (holding the state: %.4f), pelvis velocity RMS %.5f m/s "
              "(holding: %.5f); joint angle RMS %.2e rad (holding %.2e), max %.2e; pelvis position RMS %.2e m "
              "(holding %.2e); %d predictions\n",
              a.joint_qd_rms, a.joint_qd_hold_rms, a.pelvis_vel_rms, a.pelvis_vel_hold_rms, a.joint_q_rms,
              a.joint_q_hold_rms, a.joint_q_max, a.pelvis_pos_rms, a.pelvis_pos_hold_rms, a.n);
  EXPECT_GT(a.n, 1400);
  EXPECT_EQ(a.fallbacks, 0u);
  EXPECT_LT(a.pelvis_pos_rms, 0.2 * a.pelvis_pos_hold_rms) << "the prediction explains the pelvis motion over T ticks";
  EXPECT_LT(a.joint_q_rms, 0.6 * a.joint_q_hold_rms) << "and the joints'";
  EXPECT_LT(a.joint_q_max, 2e-3) << "rad, 2 ticks ahead";
  EXPECT_LT(a.joint_qd_rms, 0.1) << "rad/s: bounded, not better than holding (see above)";
  EXPECT_LT(a.pelvis_vel_rms, 0.01) << "m/s";
}

struct WalkRun {
  double com_tracking_rms_m = 0.0, max_placement_error_m = 0.0;
  bool fell = true;
  std::uint64_t predictions = 0, fallbacks = 0;
};

WalkRun Walk(const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"--scenario", "walk", "--duration", "6", "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  SimOptions o;
  std::string error;
  WalkRun w;
  EXPECT_TRUE(Parse(args, &o, &error)) << error;
  LockstepRunner r;
  EXPECT_TRUE(r.Init(o, &error)) << error;
  if (!error.empty() || r.walk() == nullptr) return w;
  while (!r.finished()) r.Tick();
  w.com_tracking_rms_m = r.walk()->figures().com_tracking_rms_m;
  w.max_placement_error_m = r.walk()->figures().max_placement_error_m;
  w.fell = r.walk()->figures().fell;
  w.predictions = r.controller().delay_predictor().stats().predictions;
  w.fallbacks = r.controller().delay_predictor().stats().fallbacks;
  return w;
}

// Standing shows no measurable effect of delays up to 8 ticks (README: the actuators close their
// impedance loops on the fresh state); walking does. With a 4-tick command latency, walking 6 s
// at 0.4 m/s: off 14.3 mm CoM tracking RMS and 6.4 mm largest placement error, on 11.8 mm and
// 3.3 mm (no delay: 12.4 mm, 6.1 mm).
TEST(DelayCompSim, WalkingWithAFourTickLatencyTracksBetterCompensated) {
  const WalkRun off = Walk({"--latency-ticks", "4"});
  const WalkRun on = Walk({"--latency-ticks", "4", "--delay-comp", "on"});
  std::printf("latency 4: CoM tracking RMS off %.2f mm on %.2f mm; largest placement error off %.2f mm on %.2f mm\n",
              1e3 * off.com_tracking_rms_m, 1e3 * on.com_tracking_rms_m, 1e3 * off.max_placement_error_m,
              1e3 * on.max_placement_error_m);
  EXPECT_FALSE(off.fell);
  EXPECT_FALSE(on.fell);
  EXPECT_LT(on.com_tracking_rms_m, 0.9 * off.com_tracking_rms_m);
  EXPECT_LT(on.max_placement_error_m, 0.75 * off.max_placement_error_m);
  EXPECT_GT(on.predictions, 3000u) << "the predictor ran in every whole-body tick";
  EXPECT_EQ(on.fallbacks, 0u);
}

TEST(DelayCompSim, OptionsRefuseBadValuesAndDefaultToTheLatency) {
  SimOptions o;
  std::string error;
  ASSERT_TRUE(Parse({"--latency-ticks", "3", "--delay-comp", "on"}, &o, &error)) << error;
  EXPECT_TRUE(o.delay_comp);
  EXPECT_EQ(o.delay_comp_ticks, 3);
  ASSERT_TRUE(Parse({"--latency-ticks", "3", "--delay-comp", "on", "--delay-comp-ticks", "2"}, &o, &error));
  EXPECT_EQ(o.delay_comp_ticks, 2);
  ASSERT_TRUE(Parse({}, &o, &error));
  EXPECT_FALSE(o.delay_comp);
  EXPECT_FALSE(Parse({"--delay-comp", "on", "--delay-comp-ticks", "9"}, &o, &error));
  EXPECT_NE(error.find("--delay-comp-ticks"), std::string::npos) << error;
  EXPECT_FALSE(Parse({"--delay-comp-ticks", "2"}, &o, &error));
  EXPECT_NE(error.find("needs --delay-comp on"), std::string::npos) << error;
  EXPECT_FALSE(Parse({"--delay-comp", "maybe"}, &o, &error));
  EXPECT_FALSE(Parse({"--latency-ticks", "9"}, &o, &error));
}

}  // namespace
}  // namespace fw::sim
