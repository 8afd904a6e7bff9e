// manipulation_test.cc: the manipulation scenarios of issue 16 in the ODE simulation (thesis
// 4.3), asserting physical outcomes from the plant's ground truth: reaching with either hand
// within 1 cm, hands commanded through the torso and through each other with every checked
// capsule pair kept apart, a key-frame trajectory timed by the momentum bound (a heavier motion
// slower), fall prevention freezing a reach pulled by a large sustained force at the hand (and
// the same run falling without it), the firmware half allocation-free, and bad scenario input
// rejected with a message.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "firmware/behaviour/standing_posture.h"
#include "tests/sim_host/manipulation/manipulation_run.h"

namespace fw::sim::manipulation_test {
namespace {

// The contact solver's creep at the default 20 QuickStep iterations (the soles slide 0.6 mm/s
// while standing, which no estimator without exteroception sees) moves a world-frame target;
// the reach tests use 50 iterations (DRCSim's setting, DESIGN.md s6: 0.2 mm/s).
SimOptions Reach(int hand, const Vec3& target, double duration_s) {
  SimOptions o;
  o.scenario = "reach";
  o.duration_s = duration_s;
  o.quiet = true;
  o.ode_iterations = 50;
  o.manipulation.hand = hand;
  o.manipulation.have_target = true;
  o.manipulation.target_m = target;
  return o;
}

void ExpectHealthy(const Record& rec) {
  EXPECT_FALSE(rec.fell);
  EXPECT_EQ(rec.final_mode, controller::ControllerMode::kBalance);
  EXPECT_EQ(rec.controller.qp_failure_ticks, 0u);
  EXPECT_EQ(rec.controller.fallbacks, 0u);
  EXPECT_EQ(rec.m.ik_failure_ticks, 0);
  EXPECT_EQ(rec.firmware_allocations, 0);
  EXPECT_LT(rec.max_com_outside_support_m, -0.05) << "the CoM came within 5 cm of the support's edge";
}

TEST(Manipulation, ReachesWithEitherHandWithinOneCentimetre) {
  const struct {
    int hand;
    Vec3 target;
  } cases[] = {{1, Vec3(0.45, -0.25, 1.10)}, {0, Vec3(0.55, 0.10, 0.90)}};
  for (const auto& c : cases) {
    Record rec;
    std::string error;
    ASSERT_TRUE(RunManipulation(Reach(c.hand, c.target, 8.0), &rec, &error)) << error;
    ExpectHealthy(rec);
    const double err = (rec.final_palm[static_cast<std::size_t>(c.hand)] - c.target).norm();
    std::printf("reach %s hand to (%.2f, %.2f, %.2f): palm error %.1f mm (ground truth), smallest pair %.1f mm\n",
                c.hand == 0 ? "left" : "right", c.target.x(), c.target.y(), c.target.z(), 1e3 * err,
                1e3 * rec.m.min_pair_distance_plant_m);
    EXPECT_LT(err, 0.008);  // 1 cm goal, 2 mm margin
    EXPECT_NEAR(rec.m.final_hand_error_m, err, 1e-9);
    EXPECT_GT(rec.m.min_pair_distance_plant_m, 0.0);
    EXPECT_FALSE(rec.m.fall_prevention_triggered);
  }
}

// The right hand commanded into the chest, then (second run) the two hands commanded through
// each other: the IK keeps every checked pair at its 2 cm margin, the plant (tracking the IK)
// never lets two checked capsules touch.
TEST(Manipulation, SelfCollisionKeepsTheHandsOutOfTheTorsoAndApart) {
  {
    Record rec;
    std::string error;
    ASSERT_TRUE(RunManipulation(Reach(1, Vec3(0.05, 0.05, 1.20), 7.0), &rec, &error)) << error;
    ExpectHealthy(rec);
    std::printf("hand into the chest: smallest pair %.1f mm (plant), %.1f mm (IK) [%s], palm stopped %.0f mm short\n",
                1e3 * rec.m.min_pair_distance_plant_m, 1e3 * rec.min_ik_pair_distance_m, rec.m.min_pair_plant.c_str(),
                1e3 * rec.m.final_hand_error_m);
    EXPECT_GE(rec.min_ik_pair_distance_m, 0.02 - 1e-3);
    EXPECT_GT(rec.m.min_pair_distance_plant_m, 0.005);
    EXPECT_GT(rec.m.final_hand_error_m, 0.03);  // it did not get there
  }
  {
    SimOptions o = Reach(1, Vec3(0.45, 0.15, 1.05), 8.0);  // right hand across to the left
    Record rec;
    std::string error;
    bool sent = false;
    ASSERT_TRUE(RunManipulation(o, &rec, &error, [&](LockstepRunner* r) {
      manipulation::ManipulationBehaviour& b = r->mutable_controller()->manipulation();
      if (!sent && b.started() && r->next_controller_time_s() > r->controller().stats().handover_t_s + 0.5) {
        // The left hand across to the right, the same height: the hands meet in front.
        sent = Ok(b.MoveHand(manipulation::kLeftHand, Vec3(0.45, -0.15, 1.05), b.ik_output().hand_rot[0], false, 0.0,
                             r->next_controller_time_s()));
      }
    })) << error;
    ASSERT_TRUE(sent);
    ExpectHealthy(rec);
    std::printf("hands through each other: smallest pair %.1f mm (plant), %.1f mm (IK) [%s], palms %.0f mm apart\n",
                1e3 * rec.m.min_pair_distance_plant_m, 1e3 * rec.min_ik_pair_distance_m, rec.m.min_pair_plant.c_str(),
                1e3 * (rec.final_palm[0] - rec.final_palm[1]).norm());
    EXPECT_GE(rec.min_ik_pair_distance_m, 0.02 - 1e-3);
    EXPECT_GT(rec.m.min_pair_distance_plant_m, 0.005);
  }
}

// A key-frame file: n frames moving the given joints by amplitude * sin(pi (i + 1) / n) from
// the standing posture.
std::string WriteKeyframes(const char* name, int n, const std::vector<std::pair<const char*, double>>& joints) {
  behaviour::HoldPostureConfig hold;
  (void)behaviour::MakeStandingHoldConfig(&hold);
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream out(path);
  out << "# " << n << " key frames\n";
  for (int i = 0; i < n; ++i) {
    const double s = std::sin(M_PI * (i + 1) / n) * (i + 1 == n ? 0.0 : 1.0);
    for (int j = 0; j < RobotModel::kNumJoints; ++j) {
      double q = hold.q_nominal_rad[static_cast<std::size_t>(j)];
      for (const auto& [joint, amp] : joints) {
        if (std::string(joint) == RobotModel::kJoints[static_cast<std::size_t>(j)].name) q += amp * s;
      }
      out << (j ? " " : "") << q;
    }
    out << "\n";
  }
  return path;
}

TEST(Manipulation, KeyframesFollowTheMomentumBoundAndHeavierMotionsTakeLonger) {
  // Light: the right arm raised forward and back (16 frames). Heavy: the same plus the back
  // pitching forward 0.45 rad and back.
  const std::string light = WriteKeyframes("light.txt", 16, {{"r_arm_shz", 0.8}, {"r_arm_shx", -0.6}, {"r_arm_ely", -0.8}});
  const std::string heavy =
      WriteKeyframes("heavy.txt", 16, {{"r_arm_shz", 0.8}, {"r_arm_shx", -0.6}, {"r_arm_ely", -0.8}, {"back_bky", 0.45}});
  double duration[2] = {0.0, 0.0};
  for (int k = 0; k < 2; ++k) {
    SimOptions o;
    o.scenario = "keyframes";
    o.quiet = true;
    o.duration_s = k == 0 ? 9.0 : 14.0;
    o.manipulation.keyframes_path = k == 0 ? light : heavy;
    Record rec;
    std::string error;
    ASSERT_TRUE(RunManipulation(o, &rec, &error)) << error;
    ExpectHealthy(rec);
    EXPECT_EQ(rec.m.keyframes, 16);
    duration[k] = rec.m.keyframe_duration_s;
    std::printf("key frames (%s): 16 frames in %.2f s, final joint error %.3f rad, smallest pair %.1f mm\n",
                k == 0 ? "arm" : "arm + back", rec.m.keyframe_duration_s, rec.m.keyframe_final_joint_error_rad,
                1e3 * rec.m.min_pair_distance_plant_m);
    EXPECT_LT(rec.m.keyframe_final_joint_error_rad, 0.03);  // back at the standing posture
    EXPECT_LT(rec.m.command_t_s + rec.m.keyframe_duration_s, o.duration_s - 1.0);  // it finished
  }
  EXPECT_GT(duration[1], 1.5 * duration[0]);
}

// Thesis 4.3.4: a hand caught by a large sustained force (150 N backwards at the right hand
// from t = 2.2 s) while it reaches up to 1.5 m. With fall prevention the robot freezes before
// the corrected capture point leaves the support and stays up; without it the reach goes on,
// the moment of the force grows with the hand's height and the robot falls.
TEST(Manipulation, FallPreventionFreezesAPulledReachThatOtherwiseFalls) {
  for (bool fp : {true, false}) {
    SimOptions o = Reach(1, Vec3(0.40, -0.25, 1.50), 10.0);
    o.ode_iterations = 20;
    o.manipulation.fall_prevention = fp;
    PushSpec p;
    p.t_s = 2.2;
    p.dur_s = 20.0;
    p.body = "r_hand";
    p.force_N = Vec3(-150.0, 0.0, 0.0);
    o.pushes.push_back(p);
    Record rec;
    std::string error;
    bool refused_ok = false;
    ASSERT_TRUE(RunManipulation(o, &rec, &error, [&](LockstepRunner* r) {
      // Once frozen, a new motion command is refused.
      manipulation::ManipulationBehaviour& b = r->mutable_controller()->manipulation();
      if (b.frozen() && !refused_ok) {
        refused_ok = b.MoveHand(1, Vec3(0.4, -0.3, 1.0), b.ik_output().hand_rot[1], false, 0.0, r->next_controller_time_s()) ==
                     Status::kNotReady;
      }
    })) << error;
    std::printf("150 N at the hand, fall prevention %s: %s, %s, smallest CCP margin %.1f mm\n", fp ? "on" : "off",
                rec.fell ? "FELL" : "standing",
                rec.m.fall_prevention_triggered ? ("frozen at " + std::to_string(rec.m.fall_prevention_t_s) + " s").c_str() : "not frozen",
                1e3 * rec.m.min_ccp_distance_m);
    if (fp) {
      EXPECT_FALSE(rec.fell);
      EXPECT_TRUE(rec.m.fall_prevention_triggered);
      EXPECT_GT(rec.m.min_ccp_distance_m, 0.0);  // the CCP never left the support
      EXPECT_TRUE(refused_ok);
      EXPECT_GE(rec.m.refused_commands, 1u);
      EXPECT_EQ(rec.firmware_allocations, 0);
    } else {
      EXPECT_TRUE(rec.fell);
      EXPECT_FALSE(rec.m.fall_prevention_triggered);
    }
  }
}

TEST(Manipulation, BadScenarioInputIsRejectedWithAMessage) {
  SimOptions o;
  std::string error, help;
  auto parse = [&](std::vector<const char*> args) {
    args.insert(args.begin(), "sim");
    return ParseSimArgs(static_cast<int>(args.size()), args.data(), &o, &error, &help);
  };
  EXPECT_EQ(parse({"--scenario", "reach"}), -1);
  EXPECT_NE(error.find("--target"), std::string::npos) << error;
  EXPECT_EQ(parse({"--scenario", "reach", "--target", "0.4,nan,1"}), -1);
  EXPECT_NE(error.find("--target"), std::string::npos) << error;
  EXPECT_EQ(parse({"--scenario", "reach", "--target", "0.4,1"}), -1);
  EXPECT_EQ(parse({"--scenario", "reach", "--target", "0.4,-0.2,1", "--hand", "middle"}), -1);
  EXPECT_NE(error.find("left or right"), std::string::npos) << error;
  EXPECT_EQ(parse({"--scenario", "keyframes"}), -1);
  EXPECT_NE(error.find("--keyframes"), std::string::npos) << error;
  EXPECT_EQ(parse({"--scenario", "reach", "--target", "0.4,-0.2,1", "--nudge", "dx=0.1"}), -1);
  EXPECT_NE(error.find("--nudge"), std::string::npos) << error;
  EXPECT_EQ(parse({"--scenario", "stand", "--hand", "left"}), -1);  // not silently ignored
  EXPECT_NE(error.find("--hand: only the manipulation scenarios"), std::string::npos) << error;
  EXPECT_EQ(parse({"--scenario", "reach", "--target", "0.4,-0.2,1", "--record", "x.rec"}), 0);  // refused at Init
  EXPECT_EQ(parse({"--scenario", "reach", "--target", "0.4,-0.2,1", "--target-rpy", "0,0,0", "--hand", "left",
                   "--nudge", "t=3,dy=0.02", "--fall-prevention", "off"}),
            0);
  EXPECT_EQ(o.manipulation.hand, 0);
  EXPECT_TRUE(o.manipulation.have_target_rpy);
  EXPECT_FALSE(o.manipulation.fall_prevention);
  ASSERT_EQ(o.manipulation.nudges.size(), 1u);
  EXPECT_EQ(o.manipulation.nudges[0].delta_m.y(), 0.02);

  // Key-frame files: errors name FILE:LINE.
  const std::string dir = ::testing::TempDir();
  std::vector<std::vector<double>> frames;
  auto write = [&](const char* name, const std::string& text) {
    const std::string p = dir + "/" + name;
    std::ofstream(p) << text;
    return p;
  };
  std::string row;
  for (int j = 0; j < RobotModel::kNumJoints; ++j) row += (j ? " " : "") + std::string("0.1");
  std::string p = write("short.txt", "# comment\n\n" + row + "\n0.1 0.2 0.3\n");
  EXPECT_FALSE(ReadKeyframeFile(p, RobotModel::kNumJoints, 32, &frames, &error));
  EXPECT_NE(error.find(p + ":4: 3 joint values, the firmware has 30"), std::string::npos) << error;
  p = write("word.txt", row + "\n" + row.substr(0, row.size() - 3) + "abc\n");
  EXPECT_FALSE(ReadKeyframeFile(p, RobotModel::kNumJoints, 32, &frames, &error));
  EXPECT_NE(error.find(p + ":2: 'abc' is not a finite number"), std::string::npos) << error;
  p = write("inf.txt", row.substr(0, row.size() - 3) + "inf\n");
  EXPECT_FALSE(ReadKeyframeFile(p, RobotModel::kNumJoints, 32, &frames, &error));
  EXPECT_NE(error.find(":1: 'inf'"), std::string::npos) << error;
  p = write("empty.txt", "# nothing\n");
  EXPECT_FALSE(ReadKeyframeFile(p, RobotModel::kNumJoints, 32, &frames, &error));
  EXPECT_NE(error.find("no key frames"), std::string::npos) << error;
  EXPECT_FALSE(ReadKeyframeFile(dir + "/missing.txt", RobotModel::kNumJoints, 32, &frames, &error));
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
  p = write("ok.txt", row + "\n" + row + "  # second\n");
  ASSERT_TRUE(ReadKeyframeFile(p, RobotModel::kNumJoints, 32, &frames, &error)) << error;
  EXPECT_EQ(frames.size(), 2u);
  std::string many;
  for (int i = 0; i < 33; ++i) many += row + "\n";
  p = write("many.txt", many);
  EXPECT_FALSE(ReadKeyframeFile(p, RobotModel::kNumJoints, 32, &frames, &error));
  EXPECT_NE(error.find(":33: more than 32 key frames"), std::string::npos) << error;
  // A frame outside the joint limits is refused by the firmware (the run reports it and stays
  // standing); LockstepRunner::Init refuses an unreadable file.
  SimOptions rec = o;
  rec.record_path = dir + "/reach.rec";
  LockstepRunner rr;
  EXPECT_FALSE(rr.Init(rec, &error));
  EXPECT_NE(error.find("not recordable"), std::string::npos) << error;
  SimOptions bad;
  bad.scenario = "keyframes";
  bad.manipulation.keyframes_path = dir + "/missing.txt";
  LockstepRunner r;
  EXPECT_FALSE(r.Init(bad, &error));
  EXPECT_NE(error.find("missing.txt: cannot open"), std::string::npos) << error;
}

}  // namespace
}  // namespace fw::sim::manipulation_test
