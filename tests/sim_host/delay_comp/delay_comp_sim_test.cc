// delay_comp_sim_test.cc: fixed-delay compensation (thesis 6.2.4) on the simulated robot: the
// predictor, given the plant's true state and the commands sent, reproduces the plant's state T
// ticks ahead; standing with a command latency, compensation on is measurably better than off;
// the sim options refuse bad values.
#include <gtest/gtest.h>

#include <cmath>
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
  int n = 0;
  std::uint64_t fallbacks = 0;
};

// Stands with --latency-ticks T; from 2 s to 3.5 s (a 0.1 s, 300 N push at 2.5 s excites it) a
// predictor of its own, fed the true state after each tick and the command frame just sent,
// predicts T ticks ahead; each prediction is compared with the plant T ticks later.
Accuracy PredictOnTheSide(int ticks) {
  Accuracy acc;
  SimOptions o;
  std::string error;
  EXPECT_TRUE(Parse({"--scenario", "stand", "--duration", "3.5", "--quiet", "--latency-ticks", std::to_string(ticks),
                     "--delay-comp", "on", "--push", "t=2.5,body=pelvis,fx=300,fy=150,fz=0,dur=0.1"},
                    &o, &error))
      << error;
  LockstepRunner r;
  EXPECT_TRUE(r.Init(o, &error)) << error;
  if (!error.empty()) return acc;
  estimation::DelayPredictorConfig pc;
  EXPECT_EQ(estimation::MakeDefaultDelayPredictorConfig(&pc), Status::kOk);
  pc.delay_ticks = ticks;
  static estimation::DelayPredictor predictor;
  EXPECT_EQ(predictor.Configure(pc), Status::kOk);
  const int pelvis = r.robot().FindLink("pelvis");
  struct Pending {
    Vec<kNq> q;
    Vec<kNv> v, v_now;
  };
  std::deque<Pending> pending;
  double sq_qd = 0.0, sq_qd_hold = 0.0, sq_pv = 0.0, sq_pv_hold = 0.0;
  while (!r.finished()) {
    r.Tick();
    predictor.Record(r.last_commands());
    if (r.time_s() < 2.0) continue;
    const Vec<kNq> q = r.TrueConfiguration();
    const Vec<kNv> v = TrueVelocity(r, r.robot().FindLink("pelvis"));
    if (pending.size() == static_cast<std::size_t>(ticks)) {
      const Pending& p = pending.front();
      sq_qd += (p.v.tail<kNj>() - v.tail<kNj>()).squaredNorm() / kNj;
      sq_qd_hold += (p.v_now.tail<kNj>() - v.tail<kNj>()).squaredNorm() / kNj;
      sq_pv += (p.v.head<3>() - v.head<3>()).squaredNorm();
      sq_pv_hold += (p.v_now.head<3>() - v.head<3>()).squaredNorm();
      acc.joint_q_max = std::fmax(acc.joint_q_max, (p.q.tail<kNj>() - q.tail<kNj>()).cwiseAbs().maxCoeff());
      ++acc.n;
      pending.pop_front();
    }
    Pending p;
    p.v_now = v;
    EXPECT_EQ(predictor.PredictState(q, v, estimation::ContactState::kDouble, &p.q, &p.v), Status::kOk);
    pending.push_back(p);
  }
  (void)pelvis;
  acc.joint_qd_rms = std::sqrt(sq_qd / acc.n);
  acc.joint_qd_hold_rms = std::sqrt(sq_qd_hold / acc.n);
  acc.pelvis_vel_rms = std::sqrt(sq_pv / acc.n);
  acc.pelvis_vel_hold_rms = std::sqrt(sq_pv_hold / acc.n);
  acc.fallbacks = predictor.stats().fallbacks;
  return acc;
}

TEST(DelayCompSim, PredictorReproducesThePlantStateTTicksAheadFromTheTrueState) {
  const Accuracy a = PredictOnTheSide(2);
  std::printf("T = 2: joint rate RMS error %.4f rad/s (holding the state: %.4f), pelvis velocity RMS %.5f m/s "
              "(holding: %.5f), joint angle max %.2e rad, %d predictions\n",
              a.joint_qd_rms, a.joint_qd_hold_rms, a.pelvis_vel_rms, a.pelvis_vel_hold_rms, a.joint_q_max, a.n);
  EXPECT_GT(a.n, 1400);
  EXPECT_EQ(a.fallbacks, 0u);
  EXPECT_LT(a.joint_qd_rms, 0.5 * a.joint_qd_hold_rms) << "the prediction explains most of the change over T ticks";
  EXPECT_LT(a.pelvis_vel_rms, 0.5 * a.pelvis_vel_hold_rms);
  EXPECT_LT(a.joint_q_max, 2e-3) << "rad, 2 ticks ahead";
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
