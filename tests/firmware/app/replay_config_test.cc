// replay_config_test.cc: a recording configures the controller as the recording run was
// configured (ReadRecordingVariant, ConfigureFromRecording: the header's variant text applied
// through the one configuration path; bad or missing files refused).
#include <cstdio>
#include <string>

#include "firmware/app/replay_loop.h"
#include "firmware/app/tick_record.h"
#include "firmware/controller/controller.h"
#include "firmware/controller/controller_variant.h"
#include "gtest/gtest.h"

namespace {

using fw::Status;
using fw::controller::ControllerVariant;

TEST(ReplayConfig, ConfigureFromRecordingAppliesTheHeader) {
  const std::string path = ::testing::TempDir() + "variant.rec";
  fw::app::TickFileHeader h;
  h.num_joints = 30;
  h.period_ns = 1000000;
  std::snprintf(h.controller.data(), h.controller.size(), "task=squat balance=on fcomp=off gravity=9.5");
  fw::app::TickWriter w;
  ASSERT_EQ(w.Open(path.c_str(), h), Status::kOk);
  ASSERT_EQ(w.Close(), Status::kOk);
  static fw::controller::Controller rc;
  ASSERT_EQ(fw::app::ConfigureFromRecording(path.c_str(), &rc), Status::kOk);
  ControllerVariant v;
  ASSERT_EQ(fw::app::ReadRecordingVariant(path.c_str(), &v), Status::kOk);
  EXPECT_EQ(v.task, fw::behaviour::BalanceTask::kSquat);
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
