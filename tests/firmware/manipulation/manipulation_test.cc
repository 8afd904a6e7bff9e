// manipulation_test.cc: the manipulation behaviour on an ideal plant (the estimate is the IK's
// own state: perfect tracking): hand moves and nudges reach their goals, the ID targets are the
// IK's state (Eq. 4.4-4.5), key frames play in order, fall prevention freezes the motion and
// refuses commands until reset, the force servo holds a force against a spring wall, bad commands
// are rejected.
#include "firmware/manipulation/manipulation.h"

#include <cmath>

#include <gtest/gtest.h>

#include "firmware/behaviour/standing_posture.h"
#include "tests/firmware/manipulation/standing_configuration.h"
#include "tests/support/alloc_counter.h"

namespace fw::manipulation {
namespace {

using Model = RobotModel;

Vec<Model::kNq> Standing() { return StandingConfiguration(); }

// An estimate at configuration q, at rest, both feet in contact.
void EstimateAt(const Vec<Model::kNq>& q, RobotDynamics* dyn, estimation::EstimatorOutput* est) {
  est->q = q;
  est->v.setZero();
  est->contact = estimation::ContactState::kDouble;
  (void)dyn->Update(q, Vec<Model::kNv>::Zero());
  for (int c = 0; c < 2; ++c) {
    const std::size_t k = static_cast<std::size_t>(c);
    (void)dyn->FramePlacement(Model::kSoles[k].frame, &est->sole_rot_world[k], &est->sole_pos_world_m[k]);
  }
  est->com_offset = estimation::ComOffsetOutput{};
  est->com_offset.lipm_height_m = dyn->CoM().z() - est->sole_pos_world_m[0].z();
  est->health.valid = true;
}

struct Rig {
  ManipulationBehaviour* m;
  RobotDynamics* dyn;
  estimation::EstimatorOutput est;
  wbc::IdTargets targets;
  std::array<Vec3, 2> no_force{{Vec3::Zero(), Vec3::Zero()}};
  double t = 0.0;
  explicit Rig(ManipulationBehaviour* behaviour, RobotDynamics* d) : m(behaviour), dyn(d) {
    ManipulationConfig cfg;
    EXPECT_EQ(MakeDefaultManipulationConfig(&cfg), Status::kOk);
    EXPECT_EQ(m->Configure(cfg), Status::kOk);
    EstimateAt(Standing(), dyn, &est);
    EXPECT_EQ(m->Start(est, t), Status::kOk);
  }
  // n ticks with the estimate following the IK state exactly.
  Status Run(int n) {
    Status s = Status::kOk;
    for (int k = 0; k < n; ++k) {
      t += 1e-3;
      s = m->Step(est, *dyn, no_force, Vec3::Zero(), t, &targets);
      if (!Ok(s)) return s;
      EstimateAt(m->ik_output().q, dyn, &est);
    }
    return s;
  }
  Vec3 Palm(int h) const { return m->ik_output().hand_pos_m[static_cast<std::size_t>(h)]; }
  Mat3 PalmRot(int h) const { return m->ik_output().hand_rot[static_cast<std::size_t>(h)]; }
};

TEST(Manipulation, MoveAndNudgeReachTheirGoalsAndIdTracksTheIkState) {
  static ManipulationBehaviour m;
  static RobotDynamics dyn;
  Rig rig(&m, &dyn);
  ASSERT_EQ(rig.Run(10), Status::kOk);
  EXPECT_EQ(m.mode(), ManipulationMode::kHold);
  const Vec3 goal = rig.Palm(kRightHand) + Vec3(0.25, 0.05, 0.2);
  const Mat3 goal_rot = Mat3(Eigen::AngleAxisd(0.4, Vec3::UnitY())) * rig.PalmRot(kRightHand);
  ASSERT_EQ(m.MoveHand(kRightHand, goal, goal_rot, true, 0.0, rig.t), Status::kOk);
  EXPECT_EQ(m.mode(), ManipulationMode::kHands);
  ASSERT_EQ(rig.Run(1000), Status::kOk);
  // Nudge while moving: 3 cm to the left.
  ASSERT_EQ(m.NudgeHand(kRightHand, Vec3(0.0, 0.03, 0.0), Vec3::Zero(), rig.t), Status::kOk);
  ASSERT_EQ(rig.Run(4000), Status::kOk);
  EXPECT_EQ(m.mode(), ManipulationMode::kHold);  // the motion finished
  EXPECT_LT((rig.Palm(kRightHand) - (goal + Vec3(0.0, 0.03, 0.0))).norm(), 2e-3);
  EXPECT_LT(Eigen::AngleAxisd(Mat3(rig.PalmRot(kRightHand) * goal_rot.transpose())).angle(), 0.01);
  // Eq. 4.4-4.5: the ID targets are the IK's state.
  const ik::IkOutput& o = m.ik_output();
  EXPECT_EQ(rig.targets.joint_q_ref_rad, o.q.tail<kNumJoints>());
  EXPECT_EQ(rig.targets.joint_qd_ref_radps, o.v.tail<kNumJoints>());
  EXPECT_EQ(rig.targets.com_pos_m, o.com_pos_m);
  EXPECT_EQ(rig.targets.com_vel_mps, o.com_vel_mps);
  EXPECT_EQ(rig.targets.torso.rot, o.torso_rot);
  EXPECT_TRUE(rig.targets.in_contact[0] && rig.targets.in_contact[1]);
  // The left hand held still.
  EXPECT_LT(m.status().hand_ik_error_m[kLeftHand], 1e-3);
}

TEST(Manipulation, KeyframesPlayInOrderAndEndOnTheLastFrame) {
  static ManipulationBehaviour m;
  static RobotDynamics dyn;
  Rig rig(&m, &dyn);
  ASSERT_EQ(rig.Run(10), Status::kOk);
  // 16 frames: the right arm raised forward and back down, the back pitching a little.
  static JointConfig frames[16];
  const Vec<Model::kNq> q0 = Standing();
  const int shx = model::FindJoint<Model>("r_arm_shz");
  const int ely = model::FindJoint<Model>("r_arm_ely");
  const int bky = model::FindJoint<Model>("back_bky");
  for (int i = 0; i < 16; ++i) {
    const double s = std::sin(M_PI * (i + 1) / 16.0);
    frames[i] = q0.tail<kNumJoints>();
    frames[i][shx] += 0.4 * s;
    frames[i][ely] += -0.3 * s;
    frames[i][bky] += 0.1 * s;
  }
  int bad = 0;
  ASSERT_EQ(m.PlayKeyframes(frames, 16, rig.t, &bad), Status::kOk);
  EXPECT_EQ(m.mode(), ManipulationMode::kKeyframes);
  const double total = m.keyframes().total_duration();
  EXPECT_GT(total, 16 * 0.2 - 1e-9);
  int last_segment = -1;
  bool monotone = true;
  const int ticks = static_cast<int>(std::ceil(total / 1e-3)) + 3000;
  for (int k = 0; k < ticks; ++k) {
    ASSERT_EQ(rig.Run(1), Status::kOk);
    const int seg = m.status().keyframe_segment;
    monotone = monotone && seg >= last_segment;
    last_segment = seg;
  }
  EXPECT_TRUE(monotone);
  EXPECT_EQ(last_segment, 16);
  EXPECT_LT((m.ik_output().q.tail<kNumJoints>() - frames[15]).cwiseAbs().maxCoeff(), 0.02);
  // Bad frames are rejected with the frame's index.
  frames[7][ely] = std::nan("");
  EXPECT_EQ(m.PlayKeyframes(frames, 16, rig.t, &bad), Status::kInvalidInput);
  EXPECT_EQ(bad, 7);
}

TEST(Manipulation, FallPreventionFreezesAndRefusesCommandsUntilReset) {
  static ManipulationBehaviour m;
  static RobotDynamics dyn;
  Rig rig(&m, &dyn);
  ASSERT_EQ(rig.Run(10), Status::kOk);
  const Vec3 goal = rig.Palm(kRightHand) + Vec3(0.3, 0.0, 0.3);
  ASSERT_EQ(m.MoveHand(kRightHand, goal, rig.PalmRot(kRightHand), true, 3.0, rig.t), Status::kOk);
  ASSERT_EQ(rig.Run(500), Status::kOk);
  EXPECT_FALSE(m.frozen());
  // A large estimated CoM offset (an external force) puts the corrected capture point outside
  // the support: the next ticks freeze.
  for (int k = 0; k < 5; ++k) {
    rig.est.com_offset.valid = true;
    rig.est.com_offset.offset_world_m = Vec3(-0.3, 0.0, 0.0);
    rig.t += 1e-3;
    ASSERT_EQ(m.Step(rig.est, dyn, rig.no_force, Vec3::Zero(), rig.t, &rig.targets), Status::kOk);
  }
  ASSERT_TRUE(m.frozen());
  EXPECT_EQ(m.mode(), ManipulationMode::kFrozen);
  EXPECT_GT(m.status().frozen_t_s, 0.0);
  const Vec3 frozen_palm = rig.Palm(kRightHand);
  ASSERT_EQ(rig.Run(2000), Status::kOk);
  EXPECT_LT((rig.Palm(kRightHand) - frozen_palm).norm(), 2e-3);  // the motion stopped
  EXPECT_GT((rig.Palm(kRightHand) - goal).norm(), 0.1);
  EXPECT_EQ(m.MoveHand(kRightHand, goal, rig.PalmRot(kRightHand), true, 0.0, rig.t), Status::kNotReady);
  EXPECT_EQ(m.NudgeHand(kLeftHand, Vec3(0.01, 0, 0), Vec3::Zero(), rig.t), Status::kNotReady);
  int bad = 0;
  const JointConfig f = Standing().tail<kNumJoints>();
  EXPECT_EQ(m.PlayKeyframes(&f, 1, rig.t, &bad), Status::kNotReady);
  EXPECT_EQ(m.PressHand(kRightHand, Vec3(-1, 0, 0), 10.0, rig.t), Status::kNotReady);
  EXPECT_EQ(m.status().refused_commands, 4u);
  m.ResetFallPrevention();
  EXPECT_FALSE(m.frozen());
  EXPECT_EQ(m.MoveHand(kRightHand, goal, rig.PalmRot(kRightHand), true, 0.0, rig.t), Status::kOk);
  ASSERT_EQ(rig.Run(5000), Status::kOk);
  EXPECT_LT((rig.Palm(kRightHand) - goal).norm(), 2e-3);
}

// Force servoing (4.3.3) on the ideal plant against a spring wall 2 cm ahead of the palm
// (5 kN/m): the wrist force settles at the desired 30 N; without wrist F/T the press is refused.
TEST(Manipulation, PressHoldsTheDesiredForceAgainstAWall) {
  static ManipulationBehaviour m;
  static RobotDynamics dyn;
  Rig rig(&m, &dyn);
  ASSERT_EQ(rig.Run(10), Status::kOk);
  EXPECT_EQ(m.PressHand(kRightHand, Vec3(-1, 0, 0), 30.0, rig.t), Status::kUnavailable);
  ManipulationConfig cfg = m.config();
  cfg.wrist_ft_available = true;
  ASSERT_EQ(m.Configure(cfg), Status::kOk);
  ASSERT_EQ(m.Start(rig.est, rig.t), Status::kOk);
  ASSERT_EQ(rig.Run(10), Status::kOk);
  const double wall_x = rig.Palm(kRightHand).x() + 0.02;
  ASSERT_EQ(m.PressHand(kRightHand, Vec3(-1, 0, 0), 30.0, rig.t), Status::kOk);
  std::array<Vec3, 2> wrist{{Vec3::Zero(), Vec3::Zero()}};
  double f = 0.0;
  for (int k = 0; k < 6000; ++k) {
    rig.t += 1e-3;
    ASSERT_EQ(m.Step(rig.est, dyn, wrist, Vec3::Zero(), rig.t, &rig.targets), Status::kOk);
    EstimateAt(m.ik_output().q, &dyn, &rig.est);
    const double pen = rig.Palm(kRightHand).x() - wall_x;
    f = pen > 0.0 ? 5000.0 * pen : 0.0;
    wrist[kRightHand] = Vec3(-f, 0.0, 0.0);  // the wall pushes the hand back (-x)
  }
  EXPECT_NEAR(f, 30.0, 0.5);
  EXPECT_TRUE(m.status().pressing);
  EXPECT_NEAR(m.status().press_force_N, 30.0, 0.5);
  EXPECT_GT(m.status().press_depth_m, 0.02);
}

TEST(Manipulation, BadCommandsAreRejected) {
  static ManipulationBehaviour m;
  static RobotDynamics dyn;
  Rig rig(&m, &dyn);
  const Mat3 r = rig.PalmRot(kRightHand);
  EXPECT_EQ(m.MoveHand(2, Vec3::Zero(), r, true, 0.0, rig.t), Status::kInvalidInput);
  EXPECT_EQ(m.MoveHand(kRightHand, Vec3(0, std::nan(""), 1), r, true, 0.0, rig.t), Status::kInvalidInput);
  EXPECT_EQ(m.MoveHand(kRightHand, Vec3(0.5, 0, 1), 2.0 * r, true, 0.0, rig.t), Status::kInvalidInput);
  EXPECT_EQ(m.NudgeHand(kLeftHand, Vec3(INFINITY, 0, 0), Vec3::Zero(), rig.t), Status::kInvalidInput);
  EXPECT_EQ(m.PressHand(kLeftHand, Vec3::Zero(), 10.0, rig.t), Status::kInvalidInput);
  EXPECT_EQ(m.PressHand(kLeftHand, Vec3(1, 0, 0), -5.0, rig.t), Status::kInvalidInput);
  EXPECT_EQ(m.mode(), ManipulationMode::kHold);
  static ManipulationBehaviour unstarted;
  EXPECT_EQ(unstarted.MoveHand(kLeftHand, Vec3::Zero(), r, true, 0.0, 0.0), Status::kNotReady);
}

TEST(Manipulation, NoAllocationsPerTick) {
  static ManipulationBehaviour m;
  static RobotDynamics dyn;
  Rig rig(&m, &dyn);
  const Vec3 goal = rig.Palm(kLeftHand) + Vec3(0.2, -0.05, 0.2);
  ASSERT_EQ(m.MoveHand(kLeftHand, goal, rig.PalmRot(kLeftHand), true, 0.0, rig.t), Status::kOk);
  test_support::AllocationCounter counter;
  ASSERT_EQ(rig.Run(2000), Status::kOk);
  EXPECT_EQ(counter.allocations(), 0);
}

}  // namespace
}  // namespace fw::manipulation
