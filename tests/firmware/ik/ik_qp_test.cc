// ik_qp_test.cc: the QP inverse kinematics (thesis 3.6): parameters, statuses and safe outputs,
// the optimum against its KKT conditions, reaching FK-generated targets (reachability oracle),
// contact anchors and their adaptation (Eq. 3.33), joint position and velocity limits (Eq. 3.41),
// Cartesian limits (Eq. 3.42), self-collision (Eq. 3.36) checked by brute-force distances, and
// zero allocations.
#include "firmware/ik/inverse_kinematics.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <string_view>

#include <gtest/gtest.h>

#include "firmware/ik/segment_distance.h"
#include "tests/firmware/ik/ik_test_support.h"
#include "tests/support/alloc_counter.h"

namespace fw::ik {
namespace {

using Model = RobotModel;

IkParams DefaultParams() {
  IkParams p;
  EXPECT_EQ(MakeDefaultIkParams(&p), Status::kOk);
  return p;
}

// Targets that hold the IK's current state: CoM, pelvis, torso where they are, joints at q.
IkTargets HoldTargets(const InverseKinematicsQp& ik) {
  IkTargets t;
  const RobotDynamics& d = ik.dynamics();
  t.com_pos_m = d.CoM();
  Vec3 p;
  (void)d.FramePlacement(ik.params().pelvis_frame, &t.pelvis_rot, &p);
  (void)d.FramePlacement(ik.params().torso_frame, &t.torso_rot, &p);
  t.joint_q_ref_rad = ik.q().tail<kNumJoints>();
  return t;
}

IkContactMeasurement NoContacts() { return IkContactMeasurement{}; }

// Arm joints referenced at the IK's own state (qd* = 0 there: damping without a pull back to
// the posture, as the manipulation behaviour does for the arms of active hands).
void FollowArms(const InverseKinematicsQp& ik, IkTargets* t) {
  for (int j = 0; j < kNumJoints; ++j) {
    if (std::string_view(Model::kJoints[static_cast<std::size_t>(j)].name).find("_arm_") != std::string_view::npos) {
      t->joint_q_ref_rad[j] = ik.q()(7 + j);
    }
  }
}


Vec3 FramePos(const RobotDynamics& d, int frame) {
  Mat3 r;
  Vec3 p;
  (void)d.FramePlacement(frame, &r, &p);
  return p;
}

// Brute-force minimum over the checked pairs of the capsule distance at q (segment distance by
// dense sampling of one segment with the exact point-segment distance to the other).
double BruteForceMinPairDistance(const IkParams& params, const ConfigVec& q) {
  static RobotDynamics dyn;
  (void)dyn.ComputeKinematics(q);
  double best = kInfinity;
  for (const CapsulePair& p : params.collision_pairs) {
    WorldCapsule a, b;
    (void)CapsuleInWorld(dyn, p.capsule_a, &a);
    (void)CapsuleInWorld(dyn, p.capsule_b, &b);
    double d = kInfinity;
    for (int i = 0; i <= 200; ++i) {
      const Vec3 pa = a.p0 + (i / 200.0) * (a.p1 - a.p0);
      d = std::fmin(d, ClosestPointsOfSegments(pa, pa, b.p0, b.p1).distance);
    }
    best = std::fmin(best, d - a.radius_m - b.radius_m);
  }
  return best;
}

TEST(IkParams, DefaultsAreValidAndBadValuesRejected) {
  IkParams p = DefaultParams();
  EXPECT_EQ(ValidateIkParams(p), Status::kOk);
  EXPECT_EQ(p.weights.joint, 0.5);   // Table 3.2
  EXPECT_EQ(p.weights.com, 10.0);
  EXPECT_EQ(p.weights.foot, 100.0);
  EXPECT_EQ(p.weights.velocity_change, 5e-3);
  EXPECT_EQ(p.gains.foot_kp, 10.0);  // 3.6.5
  EXPECT_EQ(p.gains.joint_kp, 2.0);
  EXPECT_EQ(p.collision_pairs.size(), 27u);
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_LT(p.q_min_rad[j], p.q_max_rad[j]);
    EXPECT_LE(p.qd_max_radps[j], 3.0);
  }
  auto bad = [](auto mutate) {
    IkParams q;
    (void)MakeDefaultIkParams(&q);
    mutate(&q);
    return ValidateIkParams(q);
  };
  EXPECT_EQ(bad([](IkParams* q) { q->weights.hand_linear = std::nan(""); }), Status::kInvalidInput);
  EXPECT_EQ(bad([](IkParams* q) { q->weights.com = -1.0; }), Status::kInvalidInput);
  EXPECT_EQ(bad([](IkParams* q) { q->weights.floor = 0.0; }), Status::kInvalidInput);
  EXPECT_EQ(bad([](IkParams* q) { q->gains.joint_kp = INFINITY; }), Status::kInvalidInput);
  EXPECT_EQ(bad([](IkParams* q) { q->dt_s = 0.0; }), Status::kInvalidInput);
  EXPECT_EQ(bad([](IkParams* q) { q->q_min_rad[3] = q->q_max_rad[3] + 0.1; }), Status::kInvalidInput);
  EXPECT_EQ(bad([](IkParams* q) { q->qd_max_radps[0] = 0.0; }), Status::kInvalidInput);
  EXPECT_EQ(bad([](IkParams* q) { q->hand_frames[1] = Model::kNumFrames; }), Status::kInvalidInput);
  EXPECT_EQ(bad([](IkParams* q) { q->anchor_alpha = 1.5; }), Status::kInvalidInput);
  EXPECT_EQ(bad([](IkParams* q) { q->collision_pairs[0].capsule_b = q->collision_pairs[0].capsule_a; }),
            Status::kInvalidInput);
  EXPECT_EQ(bad([](IkParams* q) { q->collision_pairs[0].margin_m = -0.01; }), Status::kInvalidInput);
  EXPECT_EQ(bad([](IkParams* q) {
              CartesianLimit l;
              l.frame = 3;
              l.lower_m.z() = 1.0;
              l.upper_m.z() = 0.5;
              (void)q->cartesian_limits.PushBack(l);
            }),
            Status::kInvalidInput);
  EXPECT_EQ(MakeDefaultIkParams(&p, -0.1), Status::kInvalidInput);
  EXPECT_EQ(MakeDefaultIkParams(&p, 0.02, 0.0), Status::kInvalidInput);
  static InverseKinematicsQp ik;
  IkParams broken = DefaultParams();
  broken.weights.floor = -1.0;
  EXPECT_EQ(ik.Configure(broken), Status::kInvalidInput);
}

TEST(Ik, NotReadyBeforeConfigureAndReset) {
  static InverseKinematicsQp ik;
  IkOutput out;
  EXPECT_EQ(ik.Step(IkTargets{}, NoContacts(), &out), Status::kNotReady);
  EXPECT_TRUE(out.used_fallback);
  EXPECT_TRUE(out.q.allFinite());
  EXPECT_EQ(ik.Reset(test::StandingConfiguration()), Status::kNotReady);
  ASSERT_EQ(ik.Configure(DefaultParams()), Status::kOk);
  EXPECT_EQ(ik.Step(IkTargets{}, NoContacts(), &out), Status::kNotReady);
  ConfigVec bad = test::StandingConfiguration();
  bad(10) = std::nan("");
  EXPECT_EQ(ik.Reset(bad), Status::kInvalidInput);
  bad = test::StandingConfiguration();
  bad(3) = 2.0;  // |quaternion| = 2
  EXPECT_EQ(ik.Reset(bad), Status::kInvalidInput);
  EXPECT_FALSE(ik.started());
}

TEST(Ik, HoldsStillWhenTargetsAreItsState) {
  static InverseKinematicsQp ik;
  ASSERT_EQ(ik.Configure(DefaultParams()), Status::kOk);
  const ConfigVec q0 = test::StandingConfiguration();
  ASSERT_EQ(ik.Reset(q0), Status::kOk);
  const IkTargets t = HoldTargets(ik);
  IkOutput out;
  for (int k = 0; k < 200; ++k) ASSERT_EQ(ik.Step(t, NoContacts(), &out), Status::kOk);
  EXPECT_LT(out.v.norm(), 1e-9);
  EXPECT_LT((out.q - q0).norm(), 1e-9);
  EXPECT_FALSE(out.used_fallback);
  // Every checked pair is clear of its margin in the standing posture.
  EXPECT_GT(out.min_pair_distance_m, 0.02);
}

// The optimum satisfies the KKT conditions of the assembled problem: stationarity
// G x + g = CI' z + z_bound, primal feasibility (rows and bounds), z >= 0, complementarity.
TEST(Ik, SolutionSatisfiesKktOfTheAssembledQp) {
  static InverseKinematicsQp ik;
  ASSERT_EQ(ik.Configure(DefaultParams()), Status::kOk);
  ASSERT_EQ(ik.Reset(test::StandingConfiguration()), Status::kOk);
  IkTargets t = HoldTargets(ik);
  // Right hand commanded through the chest: collision rows activate.
  t.hand[1].active = true;
  t.hand[1].track_orientation = false;
  t.hand[1].pos_m = FramePos(ik.dynamics(), ik.params().torso_frame) + Vec3(-0.05, 0.1, 0.3);
  IkOutput out;
  int checked = 0, with_active = 0;
  for (int k = 0; k < 3000; ++k) {
    FollowArms(ik, &t);
    ASSERT_EQ(ik.Step(t, NoContacts(), &out), Status::kOk) << "tick " << k;
    if (k % 100 != 0) continue;
    const IkProblem& p = ik.problem();
    const IkResult& r = ik.result();
    const int n = p.n;
    Vec<kNumVariables> grad = p.G.topLeftCorner(n, n) * r.x.head(n) + p.g.head(n);
    Vec<kNumVariables> dual = p.CI.topRows(p.mi).transpose() * r.z.head(p.mi) + r.z_bound.head(n);
    EXPECT_LT((grad - dual).norm(), 1e-7 * (1.0 + grad.norm()));
    for (int i = 0; i < p.mi; ++i) {
      const double res = p.CI.row(i).dot(r.x) + p.ci[i];
      EXPECT_GE(res, -1e-8);
      EXPECT_GE(r.z[i], 0.0);
      EXPECT_LT(std::fabs(r.z[i] * res), 1e-7);
    }
    for (int j = 0; j < n; ++j) {
      EXPECT_GE(r.x[j], p.lower[j] - 1e-9);
      EXPECT_LE(r.x[j], p.upper[j] + 1e-9);
    }
    ++checked;
    if (!r.active.empty()) ++with_active;
  }
  EXPECT_EQ(checked, 30);
  EXPECT_GT(with_active, 10);  // the test exercises active constraints
}

// Reachability oracle: targets are the palm poses of configurations whose arms were moved at
// random; the IK must reach them from the standing posture within 4 s to 2 mm / 0.01 rad. (The
// error converges to zero; its slow tail, about halving per second, comes from the posture,
// CoM and torso terms giving way: measured 1.7 mm at 4 s and 0.4 mm at 6 s in the worst case.)
TEST(Ik, ReachesPosesOfKnownReachableConfigurations) {
  static InverseKinematicsQp ik;
  static RobotDynamics fk;
  const IkParams params = DefaultParams();
  ASSERT_EQ(ik.Configure(params), Status::kOk);
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int reached = 0, tried = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const ConfigVec q0 = test::StandingConfiguration();
    ConfigVec qt = q0;
    for (int j = 0; j < kNumJoints; ++j) {
      const std::string_view name = Model::kJoints[static_cast<std::size_t>(j)].name;
      if (name.find("_arm_") == std::string_view::npos) continue;
      const double half = 0.5 * (params.q_max_rad[j] - params.q_min_rad[j]);
      qt(7 + j) = std::fmin(params.q_max_rad[j], std::fmax(params.q_min_rad[j], q0(7 + j) + 0.4 * half * u(rng)));
    }
    // Skip targets whose configuration is itself in collision or within the margin.
    if (BruteForceMinPairDistance(params, qt) < 0.03) continue;
    ++tried;
    (void)fk.ComputeKinematics(qt);
    ASSERT_EQ(ik.Reset(q0), Status::kOk);
    IkTargets t = HoldTargets(ik);
    for (int h = 0; h < 2; ++h) {
      HandTarget& ht = t.hand[static_cast<std::size_t>(h)];
      ht.active = true;
      (void)fk.FramePlacement(params.hand_frames[static_cast<std::size_t>(h)], &ht.rot, &ht.pos_m);
    }
    IkOutput out;
    double min_d = kInfinity;
    for (int k = 0; k < 4000; ++k) {
      FollowArms(ik, &t);
      ASSERT_EQ(ik.Step(t, NoContacts(), &out), Status::kOk);
      min_d = std::fmin(min_d, out.min_pair_distance_m);
    }
    double err = 0.0, err_rot = 0.0;
    for (int h = 0; h < 2; ++h) {
      const std::size_t k = static_cast<std::size_t>(h);
      err = std::fmax(err, (out.hand_pos_m[k] - t.hand[k].pos_m).norm());
      err_rot = std::fmax(err_rot, Eigen::AngleAxisd(Mat3(out.hand_rot[k] * t.hand[k].rot.transpose())).angle());
    }
    std::printf("reach trial %d: palm error %.2f mm, %.4f rad\n", trial, 1e3 * err, err_rot);
    if (err < 2e-3 && err_rot < 0.01) ++reached;
    EXPECT_GE(min_d, 0.02 - 1e-3) << "trial " << trial;
    // Feet stay at their anchors.
    for (int c = 0; c < 2; ++c) {
      const std::size_t k = static_cast<std::size_t>(c);
      EXPECT_LT((FramePos(ik.dynamics(), params.sole_frames[k]) - out.anchor_pos_m[k]).norm(), 1e-3);
    }
  }
  EXPECT_GE(tried, 5);
  EXPECT_EQ(reached, tried) << reached << " of " << tried << " reached";
}

TEST(Ik, JointPositionAndVelocityLimitsHoldForAnUnreachableTarget) {
  static InverseKinematicsQp ik;
  const IkParams params = DefaultParams();
  ASSERT_EQ(ik.Configure(params), Status::kOk);
  ASSERT_EQ(ik.Reset(test::StandingConfiguration()), Status::kOk);
  IkTargets t = HoldTargets(ik);
  t.hand[1].active = true;
  t.hand[1].track_orientation = false;
  t.hand[1].pos_m = FramePos(ik.dynamics(), params.hand_frames[1]) + Vec3(1.2, -0.6, 0.3);  // out of reach
  IkOutput out;
  int bound_ticks = 0;
  double err_at_7s = 0.0;
  for (int k = 0; k < 8000; ++k) {
    if (k == 7000) err_at_7s = (out.hand_pos_m[1] - t.hand[1].pos_m).norm();
    FollowArms(ik, &t);
    ASSERT_EQ(ik.Step(t, NoContacts(), &out), Status::kOk);
    for (int j = 0; j < kNumJoints; ++j) {
      ASSERT_GE(out.q(7 + j), params.q_min_rad[j] - 1e-12);
      ASSERT_LE(out.q(7 + j), params.q_max_rad[j] + 1e-12);
      ASSERT_LE(std::fabs(out.v(6 + j)), params.qd_max_radps[j] + 1e-9);
    }
    if (out.active_joint_bounds > 0) ++bound_ticks;
  }
  EXPECT_GT(bound_ticks, 100);
  // Tracked as closely as the constraints allow: the motion has stopped short of the target,
  // and the CoM stayed inside its support box (balance is not traded for reach).
  const double err = (out.hand_pos_m[1] - t.hand[1].pos_m).norm();
  std::printf("unreachable target: palm %.3f m short at 8 s (%.3f m at 7 s), |qd| %.2e\n", err, err_at_7s,
              out.v.norm());
  EXPECT_GT(err, 0.3);
  EXPECT_LT(std::fabs(err - err_at_7s), 2e-3);
  const Vec2 centre = 0.5 * (out.anchor_pos_m[0] + out.anchor_pos_m[1]).head<2>();
  const Vec2 com = out.com_pos_m.head<2>() - centre;
  EXPECT_TRUE((com.array() >= params.com_limit_lower_m.array() - 1e-6).all()) << com.transpose();
  EXPECT_TRUE((com.array() <= params.com_limit_upper_m.array() + 1e-6).all()) << com.transpose();
}

TEST(Ik, CartesianLimitKeepsThePalmAboveAPlane) {
  static InverseKinematicsQp ik;
  IkParams params = DefaultParams();
  static RobotDynamics d;
  const ConfigVec q0 = test::StandingConfiguration();
  (void)d.ComputeKinematics(q0);
  const double z0 = FramePos(d, params.hand_frames[1]).z();
  CartesianLimit lim;
  lim.frame = params.hand_frames[1];
  lim.lower_m.z() = z0 - 0.05;
  ASSERT_EQ(params.cartesian_limits.PushBack(lim), Status::kOk);
  ASSERT_EQ(ik.Configure(params), Status::kOk);
  ASSERT_EQ(ik.Reset(q0), Status::kOk);
  IkTargets t = HoldTargets(ik);
  t.hand[1].active = true;
  t.hand[1].track_orientation = false;
  t.hand[1].pos_m = FramePos(ik.dynamics(), params.hand_frames[1]) + Vec3(0.2, 0.0, -0.3);
  IkOutput out;
  double lowest = kInfinity;
  for (int k = 0; k < 5000; ++k) {
    FollowArms(ik, &t);
    ASSERT_EQ(ik.Step(t, NoContacts(), &out), Status::kOk);
    lowest = std::fmin(lowest, out.hand_pos_m[1].z());
  }
  EXPECT_GE(lowest, z0 - 0.05 - 1e-6);
  EXPECT_LT(lowest, z0 - 0.05 + 1e-3);  // it went down to the limit
  EXPECT_NEAR(out.hand_pos_m[1].x(), t.hand[1].pos_m.x(), 0.01);
}

// Commanding a hand through the torso, and the two hands through each other: every checked pair
// stays at or above its margin (brute-force distances on every tick).
TEST(Ik, SelfCollisionKeepsEveryPairAtItsMargin) {
  static InverseKinematicsQp ik;
  const IkParams params = DefaultParams();
  ASSERT_EQ(ik.Configure(params), Status::kOk);
  for (int c = 0; c < 3; ++c) {
    ASSERT_EQ(ik.Reset(test::StandingConfiguration()), Status::kOk);
    IkTargets t = HoldTargets(ik);
    const Vec3 torso = FramePos(ik.dynamics(), params.torso_frame);
    const Vec3 lh = FramePos(ik.dynamics(), params.hand_frames[0]);
    const Vec3 rh = FramePos(ik.dynamics(), params.hand_frames[1]);
    t.hand[1].active = true;
    t.hand[1].track_orientation = false;
    if (c == 0) {
      t.hand[1].pos_m = torso + Vec3(-0.05, 0.1, 0.3);  // right hand through the chest
    } else if (c == 1) {
      t.hand[1].pos_m = FramePos(ik.dynamics(), 0) + Vec3(0.0, 0.15, 0.0);  // through the pelvis
    } else {
      // Hands through each other in front of the chest.
      t.hand[0].active = true;
      t.hand[0].track_orientation = false;
      const Vec3 mid = 0.5 * (lh + rh) + Vec3(0.35, 0.0, 0.25);
      t.hand[0].pos_m = mid + Vec3(0.0, -0.15, 0.0);
      t.hand[1].pos_m = mid + Vec3(0.0, 0.15, 0.0);
    }
    IkOutput out;
    double min_reported = kInfinity, min_brute = kInfinity;
    int active = 0;
    for (int k = 0; k < 3000; ++k) {
      FollowArms(ik, &t);
      ASSERT_EQ(ik.Step(t, NoContacts(), &out), Status::kOk) << "case " << c << " tick " << k;
      min_reported = std::fmin(min_reported, out.min_pair_distance_m);
      if (k % 10 == 0) min_brute = std::fmin(min_brute, BruteForceMinPairDistance(params, out.q));
      if (out.active_collision_rows > 0) ++active;
    }
    EXPECT_GE(min_reported, 0.02 - 5e-4) << "case " << c;
    EXPECT_GE(min_brute, 0.02 - 5e-4 - 1e-4) << "case " << c;  // brute force samples 200 points
    EXPECT_GT(active, 100) << "case " << c << ": the collision constraint was never active";
  }
}

TEST(Ik, NonFiniteTargetsAreRejectedWithTheSafeOutput) {
  static InverseKinematicsQp ik;
  ASSERT_EQ(ik.Configure(DefaultParams()), Status::kOk);
  ASSERT_EQ(ik.Reset(test::StandingConfiguration()), Status::kOk);
  IkTargets t = HoldTargets(ik);
  t.hand[1].active = true;
  t.hand[1].pos_m = FramePos(ik.dynamics(), ik.params().hand_frames[1]) + Vec3(0.2, 0, 0);
  IkOutput out;
  for (int k = 0; k < 50; ++k) ASSERT_EQ(ik.Step(t, NoContacts(), &out), Status::kOk);
  const ConfigVec q_before = out.q;
  IkTargets bad = t;
  bad.hand[1].pos_m.x() = std::nan("");
  EXPECT_EQ(ik.Step(bad, NoContacts(), &out), Status::kInvalidInput);
  EXPECT_TRUE(out.used_fallback);
  EXPECT_EQ(out.v.norm(), 0.0);
  EXPECT_EQ(out.q, q_before);
  EXPECT_EQ(out.consecutive_failures, 1);
  bad = t;
  bad.joint_q_ref_rad[4] = INFINITY;
  EXPECT_EQ(ik.Step(bad, NoContacts(), &out), Status::kInvalidInput);
  EXPECT_EQ(out.consecutive_failures, 2);
  IkContactMeasurement cm;
  cm.in_contact = {true, true};
  cm.sole_pos_m[0].x() = std::nan("");
  EXPECT_EQ(ik.Step(t, cm, &out), Status::kInvalidInput);
  EXPECT_EQ(out.q, q_before);
  EXPECT_EQ(ik.Step(t, NoContacts(), &out), Status::kOk);
  EXPECT_EQ(out.consecutive_failures, 0);
  EXPECT_EQ(out.total_failures, 3u);
}

TEST(Ik, IterationCapIsReportedWithTheSafeOutput) {
  static InverseKinematicsQp ik;
  IkParams params = DefaultParams();
  params.max_qp_iterations = 1;
  // Two violated limits (palm above and in front of where it is) need two active-set changes.
  static RobotDynamics d;
  const ConfigVec q0 = test::StandingConfiguration();
  (void)d.ComputeKinematics(q0);
  CartesianLimit lim;
  lim.frame = params.hand_frames[1];
  lim.lower_m.x() = FramePos(d, lim.frame).x() + 0.01;
  lim.lower_m.z() = FramePos(d, lim.frame).z() + 0.01;
  ASSERT_EQ(params.cartesian_limits.PushBack(lim), Status::kOk);
  ASSERT_EQ(ik.Configure(params), Status::kOk);
  ASSERT_EQ(ik.Reset(q0), Status::kOk);
  const IkTargets t = HoldTargets(ik);
  IkOutput out;
  EXPECT_EQ(ik.Step(t, NoContacts(), &out), Status::kIterationLimit);
  EXPECT_TRUE(out.used_fallback);
  EXPECT_EQ(out.v.norm(), 0.0);
  EXPECT_EQ(out.q, ik.q());
  EXPECT_LT((out.q - q0).norm(), 1e-12);
}

TEST(Ik, AnchorsFollowTheMeasuredSolesByEq333) {
  static InverseKinematicsQp ik;
  const IkParams params = DefaultParams();
  ASSERT_EQ(ik.Configure(params), Status::kOk);
  ASSERT_EQ(ik.Reset(test::StandingConfiguration()), Status::kOk);
  const IkTargets t = HoldTargets(ik);
  IkContactMeasurement cm;
  cm.in_contact = {true, true};
  Vec3 start[2];
  for (int c = 0; c < 2; ++c) {
    const std::size_t k = static_cast<std::size_t>(c);
    (void)ik.dynamics().FramePlacement(params.sole_frames[k], &cm.sole_rot[k], &cm.sole_pos_m[k]);
    start[c] = cm.sole_pos_m[k];
    cm.sole_pos_m[k] += Vec3(0.01, 0.0, 0.0);  // the estimate drifted 1 cm forward
  }
  IkOutput out;
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(ik.Step(t, cm, &out), Status::kOk);
  const double expected = 0.01 * (1.0 - std::pow(1.0 - params.anchor_alpha, 1000));
  for (int c = 0; c < 2; ++c) {
    const std::size_t k = static_cast<std::size_t>(c);
    EXPECT_NEAR(out.anchor_pos_m[k].x() - start[c].x(), expected, 1e-12);
    // The IK's feet follow the anchors (high-gain contact terms).
    EXPECT_NEAR(FramePos(ik.dynamics(), params.sole_frames[k]).x() - start[c].x(), expected, 1e-3);
  }
}

TEST(Ik, NoAllocationsOverThousandsOfTicks) {
  static InverseKinematicsQp ik;
  ASSERT_EQ(ik.Configure(DefaultParams()), Status::kOk);
  ASSERT_EQ(ik.Reset(test::StandingConfiguration()), Status::kOk);
  IkTargets t = HoldTargets(ik);
  t.hand[0].active = t.hand[1].active = true;
  t.hand[0].pos_m = FramePos(ik.dynamics(), ik.params().hand_frames[0]) + Vec3(0.3, -0.2, 0.3);
  t.hand[1].pos_m = FramePos(ik.dynamics(), ik.params().hand_frames[1]) + Vec3(0.3, 0.2, 0.3);
  IkOutput out;
  test_support::AllocationCounter counter;
  for (int k = 0; k < 3000; ++k) (void)ik.Step(t, NoContacts(), &out);
  EXPECT_EQ(counter.allocations(), 0);
}

}  // namespace
}  // namespace fw::ik
