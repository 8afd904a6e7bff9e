// recovery_config_test.cc: the recovery-step configuration of the controller: the variant key
// recovery=on, ApplyRecoveryConfig, and Configure's refusals (recovery steps only start from the
// standing balance: never configured with manipulation or walking on command).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "firmware/controller/controller.h"
#include "firmware/controller/controller_variant.h"

namespace fw::controller {
namespace {

TEST(RecoveryConfig, VariantKeyRoundTripsAndConfiguresTheWalkingForRecovery) {
  ControllerVariant v;
  v.balance_enabled = true;
  char text[64];
  ASSERT_TRUE(FormatControllerVariant(v, text, sizeof(text)));
  EXPECT_EQ(std::strstr(text, "recovery"), nullptr) << "off is not written: old recordings keep their header";
  v.recovery = true;
  v.task = behaviour::BalanceTask::kStandOnLeft;  // the longest task name still fits
  ASSERT_TRUE(FormatControllerVariant(v, text, sizeof(text))) << text;
  ControllerVariant back;
  ASSERT_EQ(ParseControllerVariant(text, &back), Status::kOk) << text;
  EXPECT_TRUE(back.recovery);
  EXPECT_EQ(ParseControllerVariant("recovery=maybe", &back), Status::kParseError);
  v.task = behaviour::BalanceTask::kStand;
  static ControllerConfig c;  // ~ 100 kB: static
  ASSERT_EQ(MakeControllerConfig(v, &c), Status::kOk);
  EXPECT_TRUE(c.recovery.enabled);
  EXPECT_EQ(c.behaviour, BehaviourKind::kStand);
  EXPECT_EQ(c.walking.middle.strategy, walking::MiddleStrategy::kPlacement);
  EXPECT_FALSE(c.walking.handoff.synchronous);
  static Controller controller;  // ~1.4 MB: static
  ASSERT_EQ(controller.Configure(c), Status::kOk);
  EXPECT_FALSE(controller.recovering());
  EXPECT_EQ(controller.recovery_stats().started, 0u);
  // Not from manipulation or a walking configuration; not with a bad recovery configuration.
  ControllerConfig bad = c;
  bad.behaviour = BehaviourKind::kManipulate;
  EXPECT_EQ(controller.Configure(bad), Status::kInvalidInput);
  bad = c;
  bad.behaviour = BehaviourKind::kWalk;
  EXPECT_EQ(controller.Configure(bad), Status::kInvalidInput);
  bad = c;
  bad.recovery.max_steps = 9;
  EXPECT_EQ(controller.Configure(bad), Status::kInvalidInput);
  bad = c;
  bad.recovery.trigger_excursion_m = std::nan("");
  EXPECT_EQ(controller.Configure(bad), Status::kInvalidInput);
}

}  // namespace
}  // namespace fw::controller
