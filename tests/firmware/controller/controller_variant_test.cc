// controller_variant_test.cc: the controller variant stored in tick recordings: text round trip
// (every field, doubles read back bit for bit), defaults, rejection of bad text, the one
// configuration path (MakeControllerConfig), and ConfigureFromRecording applying a recording's
// variant to the controller is tested with the replay loop (tests/firmware/app).
#include <cstring>

#include "firmware/controller/controller.h"
#include "firmware/controller/controller_variant.h"
#include "gtest/gtest.h"

namespace {

using fw::Status;
using fw::controller::ControllerVariant;

TEST(ControllerVariant, TextRoundTripIsExact) {
  for (fw::behaviour::BalanceTask t : {fw::behaviour::BalanceTask::kStand, fw::behaviour::BalanceTask::kShiftLeft,
                                       fw::behaviour::BalanceTask::kSquat, fw::behaviour::BalanceTask::kStandOnLeft}) {
    for (double g : {0.0, 9.81, 1.62, 3.7211, 9.80665}) {
      ControllerVariant v;
      v.task = t;
      v.balance_enabled = g != 0.0;
      v.force_compensation = g == 0.0;
      v.gravity_mps2 = g;
      char text[96];
      ASSERT_TRUE(fw::controller::FormatControllerVariant(v, text, 64)) << text;
      ControllerVariant back;
      ASSERT_EQ(fw::controller::ParseControllerVariant(text, &back), Status::kOk) << text;
      EXPECT_EQ(back.task, v.task) << text;
      EXPECT_EQ(back.balance_enabled, v.balance_enabled) << text;
      EXPECT_EQ(back.force_compensation, v.force_compensation) << text;
      EXPECT_EQ(std::memcmp(&back.gravity_mps2, &v.gravity_mps2, sizeof(double)), 0) << text;
    }
  }
  // 17 significant digits with the longest task name do not fit 64 bytes: reported.
  ControllerVariant v;
  v.task = fw::behaviour::BalanceTask::kStandOnLeft;
  v.gravity_mps2 = 1.0 / 3.0;
  char text[64];
  EXPECT_FALSE(fw::controller::FormatControllerVariant(v, text, sizeof(text)));
  EXPECT_EQ(std::strlen(text), 63u);
}

TEST(ControllerVariant, EmptyTextGivesTheDefaultsAndBadTextIsRefused) {
  ControllerVariant v;
  v.balance_enabled = true;
  ASSERT_EQ(fw::controller::ParseControllerVariant("", &v), Status::kOk);
  EXPECT_FALSE(v.balance_enabled);  // the default: hold posture for ever, as fw-robot runs
  EXPECT_EQ(v.task, fw::behaviour::BalanceTask::kStand);
  ASSERT_EQ(fw::controller::ParseControllerVariant("balance=on", &v), Status::kOk);
  EXPECT_TRUE(v.balance_enabled);
  for (const char* bad : {"task=walk", "balance=yes", "gravity=-1", "gravity=nan", "gravity=9.81x", "speed=1",
                          "balance", "=on"}) {
    ControllerVariant w;
    EXPECT_EQ(fw::controller::ParseControllerVariant(bad, &w), Status::kParseError) << bad;
  }
}

TEST(ControllerVariant, MakeControllerConfigAppliesEveryField) {
  ControllerVariant v;
  v.task = fw::behaviour::BalanceTask::kShiftLeft;
  v.balance_enabled = true;
  v.force_compensation = false;
  v.gravity_mps2 = 3.7;
  fw::controller::ControllerConfig c;
  ASSERT_EQ(fw::controller::MakeControllerConfig(v, &c), Status::kOk);
  fw::controller::ControllerConfig d;
  ASSERT_EQ(fw::controller::MakeDefaultControllerConfig(fw::behaviour::BalanceTask::kShiftLeft, &d), Status::kOk);
  EXPECT_TRUE(c.balance_enabled);
  EXPECT_FALSE(c.force_compensation);
  EXPECT_FALSE(c.offset_com_target);
  EXPECT_EQ(c.estimator.gravity_mps2, 3.7);
  EXPECT_EQ(c.balance.script.size(), d.balance.script.size());
  // Gravity 0 keeps the default.
  v.gravity_mps2 = 0.0;
  ASSERT_EQ(fw::controller::MakeControllerConfig(v, &c), Status::kOk);
  EXPECT_EQ(c.estimator.gravity_mps2, d.estimator.gravity_mps2);
}

// The behaviour key: written only when it is not stand (stand headers unchanged), read back;
// the manipulation variant makes the IK lean into the CoM offset instead of the ID.
TEST(ControllerVariant, BehaviourKeyRoundTripsAndConfiguresManipulation) {
  ControllerVariant v;
  v.balance_enabled = true;
  char text[64];
  ASSERT_TRUE(fw::controller::FormatControllerVariant(v, text, sizeof(text)));
  EXPECT_EQ(std::strstr(text, "behaviour"), nullptr) << text;
  v.behaviour = fw::controller::BehaviourKind::kManipulate;
  ASSERT_TRUE(fw::controller::FormatControllerVariant(v, text, sizeof(text)));
  EXPECT_NE(std::strstr(text, " behaviour=manipulate"), nullptr) << text;
  ControllerVariant back;
  ASSERT_EQ(fw::controller::ParseControllerVariant(text, &back), Status::kOk) << text;
  EXPECT_EQ(back.behaviour, fw::controller::BehaviourKind::kManipulate);
  ASSERT_EQ(fw::controller::ParseControllerVariant("behaviour=stand", &back), Status::kOk);
  EXPECT_EQ(back.behaviour, fw::controller::BehaviourKind::kStand);
  for (const char* bad : {"behaviour=walk_fast", "behaviour=", "behaviour=Manipulate"}) {
    ControllerVariant w;
    EXPECT_EQ(fw::controller::ParseControllerVariant(bad, &w), Status::kParseError) << bad;
  }
  fw::controller::ControllerConfig c;
  ASSERT_EQ(fw::controller::MakeControllerConfig(v, &c), Status::kOk);
  EXPECT_EQ(c.behaviour, fw::controller::BehaviourKind::kManipulate);
  EXPECT_TRUE(c.force_compensation);
  EXPECT_FALSE(c.offset_com_target);
  EXPECT_TRUE(c.manipulation.lean_into_com_offset);
  v.force_compensation = false;
  ASSERT_EQ(fw::controller::MakeControllerConfig(v, &c), Status::kOk);
  EXPECT_FALSE(c.manipulation.lean_into_com_offset);
  static fw::controller::Controller controller;
  EXPECT_EQ(controller.Configure(c), Status::kOk);
  EXPECT_STREQ(controller.active_behaviour().name(), "manipulate");
}

// The walk key (issue 14): only a walking variant writes it, it reads back bit for bit, and it
// selects the walking behaviour with its tuning and the forward walk command.
TEST(ControllerVariant, WalkKeyRoundTripsAndSelectsTheWalkingBehaviour) {
  ControllerVariant stand;
  stand.balance_enabled = true;
  char text[64];
  ASSERT_TRUE(fw::controller::FormatControllerVariant(stand, text, sizeof(text)));
  EXPECT_EQ(std::strstr(text, "walk="), nullptr) << text;
  for (double w : {0.0, 0.4, 0.35, 0.123456789}) {
    ControllerVariant v;
    v.balance_enabled = true;
    v.gravity_mps2 = 9.81;
    v.walk_speed_mps = w;
    ASSERT_TRUE(fw::controller::FormatControllerVariant(v, text, sizeof(text))) << text;
    EXPECT_NE(std::strstr(text, " walk="), nullptr) << text;
    ControllerVariant back;
    ASSERT_EQ(fw::controller::ParseControllerVariant(text, &back), Status::kOk) << text;
    EXPECT_EQ(std::memcmp(&back.walk_speed_mps, &v.walk_speed_mps, sizeof(double)), 0) << text;
  }
  // 17 significant digits of speed next to gravity 9.81 do not fit a header's 64 bytes: reported.
  ControllerVariant long_speed;
  long_speed.gravity_mps2 = 9.81;
  long_speed.walk_speed_mps = 1.0 / 3.0;
  EXPECT_FALSE(fw::controller::FormatControllerVariant(long_speed, text, sizeof(text)));
  for (const char* bad : {"walk=", "walk=-0.1", "walk=nan", "walk=inf", "walk=0.4m", "walk=fast"}) {
    ControllerVariant w;
    EXPECT_EQ(fw::controller::ParseControllerVariant(bad, &w), Status::kParseError) << bad;
  }
  ControllerVariant v;
  ASSERT_EQ(fw::controller::ParseControllerVariant("balance=on walk=0.4", &v), Status::kOk);
  fw::controller::ControllerConfig c;
  ASSERT_EQ(fw::controller::MakeControllerConfig(v, &c), Status::kOk);
  EXPECT_EQ(c.behaviour, fw::controller::BehaviourKind::kWalk);
  EXPECT_STREQ(fw::controller::BehaviourKindName(c.behaviour), "walk");
  EXPECT_EQ(c.walk_command.kind, fw::walking::MotionKind::kWalkVelocity);
  EXPECT_EQ(c.walk_command.velocity.vx_mps, 0.4);
  EXPECT_FALSE(c.walking.handoff.synchronous) << "the planner runs after the tick";
  EXPECT_EQ(c.joint.alpha, fw::walking::kWalkingVelocityAlpha);
  fw::controller::ControllerConfig d;
  ASSERT_EQ(fw::controller::MakeControllerConfig(stand, &d), Status::kOk);
  EXPECT_EQ(d.behaviour, fw::controller::BehaviourKind::kStand);
  EXPECT_EQ(d.walk_command.kind, fw::walking::MotionKind::kNone);
  EXPECT_NE(c.id.weights.com, d.id.weights.com) << "the walking ID weights";
  static fw::controller::Controller controller;  // large: static
  EXPECT_EQ(controller.Configure(c), Status::kOk);
  EXPECT_STREQ(controller.active_behaviour().name(), "walk");
  fw::walking::CommandCheck check;
  EXPECT_EQ(controller.SetMotionCommand(c.walk_command, &check), Status::kNotReady) << "before whole-body control";
  EXPECT_FALSE(controller.PlannerWorkPending());
}

}  // namespace
