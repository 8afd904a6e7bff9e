// keyframe_test.cc: key-frame trajectories (thesis 4.3.2): FK targets of each frame with the feet
// on the anchors, the momentum bound on every segment (and binding), a heavier motion getting
// longer durations, linear interpolation, and the rejections.
#include "firmware/manipulation/keyframe_trajectory.h"

#include <cmath>
#include <cstdio>
#include <string_view>

#include <gtest/gtest.h>

#include "firmware/behaviour/standing_posture.h"
#include "tests/firmware/manipulation/standing_configuration.h"

namespace fw::manipulation {
namespace {

using Model = RobotModel;

Vec<Model::kNq> Standing() { return StandingConfiguration(); }

int Joint(const char* name) { return model::FindJoint<Model>(name); }

// f[joint] moved by d towards the middle of its range if d would leave it (keeps frames valid).
void Shift(JointConfig* f, const char* name, double d) {
  const int j = Joint(name);
  const model::JointInfo& info = Model::kJoints[static_cast<std::size_t>(j)];
  double x = (*f)[j] + d;
  if (x > info.upper || x < info.lower) x = (*f)[j] - d;
  (*f)[j] = x;
}

KeyframeFrames Ids() {
  KeyframeFrames ids;
  ids.sole = {model::FindFrame<Model>("l_sole"), model::FindFrame<Model>("r_sole")};
  ids.hand = {model::FindFrame<Model>("l_palm"), model::FindFrame<Model>("r_palm")};
  ids.pelvis = 0;
  ids.torso = model::FindFrame<Model>("utorso");
  return ids;
}

struct StandingSetup {
  Vec<Model::kNq> q = Standing();
  std::array<Vec3, 2> anchor_pos;
  std::array<Mat3, 2> anchor_rot;
  StandingSetup() {
    static RobotDynamics d;
    (void)d.ComputeKinematics(q);
    for (int c = 0; c < 2; ++c) (void)d.FramePlacement(Ids().sole[static_cast<std::size_t>(c)], &anchor_rot[static_cast<std::size_t>(c)], &anchor_pos[static_cast<std::size_t>(c)]);
  }
};

TEST(Keyframes, TargetsAreTheForwardKinematicsOfEachFrameOnTheAnchors) {
  static KeyframeTrajectory kt;
  StandingSetup s;
  JointConfig frames[3];
  for (JointConfig& f : frames) f = s.q.tail<kNumJoints>();
  Shift(&frames[0], "r_arm_shx", 0.5);
  frames[1] = frames[0];
  Shift(&frames[1], "r_arm_ely", -0.4);
  frames[2] = frames[1];
  Shift(&frames[2], "back_bky", 0.2);
  int bad = 0;
  ASSERT_EQ(kt.Plan(s.q, s.anchor_pos, s.anchor_rot, frames, 3, Ids(), KeyframeLimits{}, 1.0, &bad), Status::kOk);
  EXPECT_EQ(bad, -1);
  ASSERT_EQ(kt.num_segments(), 3);
  static RobotDynamics d;
  double t = 1.0;
  for (int k = 0; k < 3; ++k) {
    t += kt.segment_duration(k);
    const KeyframeSample smp = kt.Sample(t - 1e-9);  // the end of segment k = frame k + 1
    EXPECT_LT((smp.q_rad - frames[k]).norm(), 1e-6);
    // Independent FK: the frame's joints with the base placed so the soles' mean is on the
    // anchors' mean. Check the soles then coincide with the anchors and the palm targets match.
    Vec<Model::kNq> q = model::NeutralConfiguration<Model>();
    q.tail<kNumJoints>() = frames[k];
    (void)d.ComputeKinematics(q);
    Mat3 rl, rr, rp;
    Vec3 pl, pr, pp;
    (void)d.FramePlacement(Ids().sole[0], &rl, &pl);
    (void)d.FramePlacement(Ids().sole[1], &rr, &pr);
    (void)d.FramePlacement(Ids().hand[1], &rp, &pp);
    // The standing legs are unchanged, so the placement is the standing base: palm relative to
    // the sole midpoint agrees.
    const Vec3 rel_fk = pp - 0.5 * (pl + pr);
    const Vec3 rel_tg = smp.hand_pos_m[1] - 0.5 * (s.anchor_pos[0] + s.anchor_pos[1]);
    EXPECT_LT((rel_fk - rel_tg).norm(), 1e-6) << "frame " << k;
    EXPECT_LT((rp - smp.hand_rot[1]).norm(), 1e-6);
  }
  const KeyframeSample end = kt.Sample(1e6);
  EXPECT_TRUE(end.finished);
  EXPECT_LT((end.q_rad - frames[2]).norm(), 1e-12);
  EXPECT_EQ(end.qd_radps.norm(), 0.0);
}

TEST(Keyframes, MomentumBoundTimesEverySegmentAndHeavierMotionsTakeLonger) {
  static KeyframeTrajectory kt;
  static RobotDynamics d;
  StandingSetup s;
  KeyframeLimits lim;
  // A wrist rotation (light) and a back pitch of the same angle (heavy: the whole upper body).
  JointConfig wrist = s.q.tail<kNumJoints>(), back = s.q.tail<kNumJoints>();
  wrist[Joint("r_arm_wry")] += 0.3;
  back[Joint("back_bky")] += 0.3;
  int bad = 0;
  ASSERT_EQ(kt.Plan(s.q, s.anchor_pos, s.anchor_rot, &wrist, 1, Ids(), lim, 0.0, &bad), Status::kOk);
  const double t_wrist = kt.segment_duration(0);
  ASSERT_EQ(kt.Plan(s.q, s.anchor_pos, s.anchor_rot, &back, 1, Ids(), lim, 0.0, &bad), Status::kOk);
  const double t_back = kt.segment_duration(0);
  std::printf("segment durations for 0.3 rad: wrist %.3f s, back pitch %.3f s\n", t_wrist, t_back);
  EXPECT_EQ(t_wrist, lim.min_segment_s);
  EXPECT_GT(t_back, 3.0 * t_wrist);
  // The bound binds: the momentum of the finite-difference velocity at the start frame (base
  // still, the legs unchanged) equals the bound for the binding part.
  {
    Vec<Model::kNv> dv = Vec<Model::kNv>::Zero();
    dv(6 + Joint("back_bky")) = 0.3 / t_back;
    (void)d.ComputeKinematics(s.q);
    d.ComputeCentroidalMatrix();
    const Vec6 h = d.Cmm() * dv;
    const double ratio = std::fmax(h.head<3>().norm() / lim.max_linear_momentum_kgmps,
                                   h.tail<3>().norm() / lim.max_angular_momentum_kgm2ps);
    EXPECT_LE(ratio, 1.0 + 1e-9);
    EXPECT_GT(ratio, 0.9);  // C at the other end frame may bind instead
  }
  // Doubling the angular momentum bound halves a segment bound by it.
  KeyframeLimits lim2 = lim;
  lim2.max_angular_momentum_kgm2ps *= 2.0;
  lim2.max_linear_momentum_kgmps *= 2.0;
  ASSERT_EQ(kt.Plan(s.q, s.anchor_pos, s.anchor_rot, &back, 1, Ids(), lim2, 0.0, &bad), Status::kOk);
  EXPECT_NEAR(kt.segment_duration(0), 0.5 * t_back, 1e-9);
  // Linear interpolation: halfway in time is halfway in joint space, constant velocity.
  ASSERT_EQ(kt.Plan(s.q, s.anchor_pos, s.anchor_rot, &back, 1, Ids(), lim, 0.0, &bad), Status::kOk);
  const KeyframeSample half = kt.Sample(0.5 * t_back);
  EXPECT_NEAR(half.q_rad[Joint("back_bky")], s.q(7 + Joint("back_bky")) + 0.15, 1e-12);
  EXPECT_NEAR(half.qd_radps[Joint("back_bky")], 0.3 / t_back, 1e-12);
}

TEST(Keyframes, RejectsBadFrames) {
  static KeyframeTrajectory kt;
  StandingSetup s;
  JointConfig frames[3];
  for (JointConfig& f : frames) f = s.q.tail<kNumJoints>();
  int bad = 0;
  frames[1][4] = std::nan("");
  EXPECT_EQ(kt.Plan(s.q, s.anchor_pos, s.anchor_rot, frames, 3, Ids(), KeyframeLimits{}, 0.0, &bad), Status::kInvalidInput);
  EXPECT_EQ(bad, 1);
  frames[1] = s.q.tail<kNumJoints>();
  frames[2][Joint("l_leg_kny")] = -0.5;  // below its lower limit 0
  EXPECT_EQ(kt.Plan(s.q, s.anchor_pos, s.anchor_rot, frames, 3, Ids(), KeyframeLimits{}, 0.0, &bad), Status::kInvalidInput);
  EXPECT_EQ(bad, 2);
  EXPECT_FALSE(kt.planned());
  EXPECT_EQ(kt.Plan(s.q, s.anchor_pos, s.anchor_rot, frames, 0, Ids(), KeyframeLimits{}, 0.0, &bad), Status::kInvalidInput);
  EXPECT_EQ(bad, -1);
  static JointConfig many[kMaxKeyframes + 1];
  EXPECT_EQ(kt.Plan(s.q, s.anchor_pos, s.anchor_rot, many, kMaxKeyframes + 1, Ids(), KeyframeLimits{}, 0.0, &bad),
            Status::kCapacityExceeded);
  KeyframeLimits lim;
  lim.max_linear_momentum_kgmps = 0.0;
  EXPECT_EQ(kt.Plan(s.q, s.anchor_pos, s.anchor_rot, frames, 1, Ids(), lim, 0.0, &bad), Status::kInvalidInput);
}

}  // namespace
}  // namespace fw::manipulation
