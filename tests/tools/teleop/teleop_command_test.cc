// teleop_command_test.cc: fw-teleop's command language: every command parses into the message
// fields, and each kind of mistake is refused with an error that names the command and the field.
#include "tools/teleop/teleop_command.h"

#include <gtest/gtest.h>

namespace fw::teleop {
namespace {

std::string Error(const std::vector<std::string>& t) {
  TeleopStep s;
  std::string e;
  EXPECT_FALSE(ParseTeleopCommand(t, &s, &e));
  return e;
}

TEST(TeleopCommand, CommandsBecomeMessageFields) {
  TeleopStep s;
  std::string e;
  ASSERT_TRUE(ParseTeleopCommand({"walk", "vx=0.3", "wz=-0.1", "distance=2"}, &s, &e)) << e;
  EXPECT_EQ(s.command.type, op::MessageType::kWalkVelocity);
  EXPECT_EQ(s.command.vx_mps, 0.3);
  EXPECT_EQ(s.command.wz_radps, -0.1);
  EXPECT_EQ(s.command.distance_m, 2.0);
  ASSERT_TRUE(ParseTeleopCommand({"footsteps", "left:0.3:0.1", "r:0.6:-0.1:0.1:0.7:0.05"}, &s, &e)) << e;
  EXPECT_EQ(s.command.num_steps, 2);
  EXPECT_EQ(s.command.steps[1].side, 1);
  EXPECT_EQ(s.command.steps[1].yaw_rad, 0.1);
  EXPECT_EQ(s.command.steps[1].duration_s, 0.7);
  EXPECT_EQ(s.command.steps[1].z_m, 0.05);
  ASSERT_TRUE(ParseTeleopCommand({"reach", "hand=right", "x=0.5", "y=-0.3", "z=1", "orient=yes"}, &s, &e)) << e;
  EXPECT_EQ(s.command.reach.hand, 1);
  EXPECT_TRUE(s.command.reach.track_orientation);
  for (const char* c : {"heartbeat", "stand", "stop", "estop", "reset"}) EXPECT_TRUE(ParseTeleopCommand({c}, &s, &e)) << c;
  ASSERT_TRUE(ParseTeleopCommand({"until", "walk=standing", "12"}, &s, &e)) << e;
  EXPECT_TRUE(s.is_until);
  EXPECT_EQ(s.until_field, "walk");
  EXPECT_EQ(s.until_value, "standing");
  EXPECT_EQ(s.wait_s, 12.0);
  ASSERT_TRUE(ParseTeleopCommand({"wait", "1.5"}, &s, &e));
  EXPECT_TRUE(s.is_wait);
  EXPECT_EQ(s.wait_s, 1.5);
}

TEST(TeleopCommand, ErrorsNameTheField) {
  EXPECT_EQ(Error({"walk", "vx=fast"}), "walk: vx: 'fast' is not a finite number");
  EXPECT_EQ(Error({"walk", "vx=nan"}), "walk: vx: 'nan' is not a finite number");
  EXPECT_EQ(Error({"walk", "vz=1"}), "walk: unknown field 'vz' (vx, vy, wz, step_time, distance)");
  EXPECT_EQ(Error({"walk", "vx=1", "vx=2"}), "walk: field 'vx' given twice");
  EXPECT_EQ(Error({"walk", "step_time=-1"}), "walk: step_time: must be >= 0 (0: the default)");
  EXPECT_EQ(Error({"reach", "hand=left", "x=1", "y=0"}), "reach: missing field z=");
  EXPECT_EQ(Error({"reach", "hand=middle", "x=1", "y=0", "z=0"}), "reach: hand: 'middle' is neither left nor right");
  EXPECT_NE(Error({"reach", "hand=left", "x=1", "y=0", "z=0", "qw=2"}).find("reach: qw,qx,qy,qz"), std::string::npos);
  EXPECT_EQ(Error({"footsteps", "up:1:2"}), "footsteps: step 1: side: 'up' is neither left nor right");
  EXPECT_EQ(Error({"footsteps", "left:1:2", "right:1"}), "footsteps: step 2: expected SIDE:X:Y[:YAW[:DURATION[:Z]]], got 'right:1'");
  EXPECT_EQ(Error({"stop", "now"}), "stop: takes no fields, got 'now'");
  EXPECT_EQ(Error({"jump"}), "unknown command 'jump' (heartbeat, stand, stop, estop, reset, walk, footsteps, reach, wait, until)");
  EXPECT_EQ(Error({"until", "speed=1"}),
            "until: 'speed=1' is not FIELD=VALUE with FIELD one of mode, behaviour, walk, startup, channel, stop, trip, estimate");
  EXPECT_EQ(Error({"until", "mode=balance", "0"}), "until: timeout: '0' outside (0, 3600]");
  EXPECT_EQ(Error({"wait", "-1"}), "wait: seconds: '-1' outside [0, 3600]");
}

TEST(TeleopCommand, ScriptErrorsNameTheLine) {
  std::vector<TeleopStep> steps;
  std::string e;
  ASSERT_TRUE(ParseTeleopScript("# drive\nwait 1\nwalk vx=0.2  # forward\n\nstop\n", "s.txt", &steps, &e)) << e;
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps[1].line, 3);
  steps.clear();
  EXPECT_FALSE(ParseTeleopScript("wait 1\nwalk vx=0.2 vz=1\n", "s.txt", &steps, &e));
  EXPECT_EQ(e, "s.txt:2: walk: unknown field 'vz' (vx, vy, wz, step_time, distance)");
}

}  // namespace
}  // namespace fw::teleop
