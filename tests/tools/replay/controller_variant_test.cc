// controller_variant_test.cc: the controller variant stored in tick recordings: text round trip
// (every field, doubles read back bit for bit), defaults, rejection of bad text, and
// ConfigureFromRecording applying a recording's variant to the robot controller.
#include <cstring>
#include <string>

#include "firmware/app/robot_controller.h"
#include "firmware/app/tick_record.h"
#include "gtest/gtest.h"

namespace {

using fw::Status;
using fw::app::ControllerVariant;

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
      ASSERT_TRUE(fw::app::FormatControllerVariant(v, text, 64)) << text;
      ControllerVariant back;
      ASSERT_EQ(fw::app::ParseControllerVariant(text, &back), Status::kOk) << text;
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
  EXPECT_FALSE(fw::app::FormatControllerVariant(v, text, sizeof(text)));
  EXPECT_EQ(std::strlen(text), 63u);
}

TEST(ControllerVariant, EmptyTextGivesTheDefaultsAndBadTextIsRefused) {
  ControllerVariant v;
  v.balance_enabled = true;
  ASSERT_EQ(fw::app::ParseControllerVariant("", &v), Status::kOk);
  EXPECT_FALSE(v.balance_enabled);  // the default: hold posture for ever, as fw-robot runs
  EXPECT_EQ(v.task, fw::behaviour::BalanceTask::kStand);
  ASSERT_EQ(fw::app::ParseControllerVariant("balance=on", &v), Status::kOk);
  EXPECT_TRUE(v.balance_enabled);
  for (const char* bad : {"task=walk", "balance=yes", "gravity=-1", "gravity=nan", "gravity=9.81x", "speed=1",
                          "balance", "=on"}) {
    ControllerVariant w;
    EXPECT_EQ(fw::app::ParseControllerVariant(bad, &w), Status::kParseError) << bad;
  }
}

TEST(ControllerVariant, ConfigureFromRecordingAppliesTheHeader) {
  const std::string path = ::testing::TempDir() + "variant.rec";
  fw::app::TickFileHeader h;
  h.num_joints = 30;
  h.period_ns = 1000000;
  std::snprintf(h.controller.data(), h.controller.size(), "task=squat balance=on fcomp=off gravity=9.5");
  fw::app::TickWriter w;
  ASSERT_EQ(w.Open(path.c_str(), h), Status::kOk);
  ASSERT_EQ(w.Close(), Status::kOk);
  static fw::app::RobotController rc;
  ASSERT_EQ(fw::app::ConfigureFromRecording(path.c_str(), &rc), Status::kOk);
  EXPECT_EQ(rc.variant().task, fw::behaviour::BalanceTask::kSquat);
  EXPECT_TRUE(rc.config().balance_enabled);
  EXPECT_FALSE(rc.config().force_compensation);
  EXPECT_FALSE(rc.config().offset_com_target);
  EXPECT_EQ(rc.config().estimator.gravity_mps2, 9.5);
  std::snprintf(h.controller.data(), h.controller.size(), "task=fly");
  ASSERT_EQ(w.Open(path.c_str(), h), Status::kOk);
  ASSERT_EQ(w.Close(), Status::kOk);
  EXPECT_EQ(fw::app::ConfigureFromRecording(path.c_str(), &rc), Status::kParseError);
  EXPECT_NE(fw::app::ConfigureFromRecording((path + ".missing").c_str(), &rc), Status::kOk);
}

}  // namespace
