// model_error_options_test.cc: sim's modelling-error options (--torque-offset,
// --torque-sensor-offset, --mass-add, --model-error-comp[-start]): parsing, the messages that
// name the bad input, and the checks against the robot at Init (unknown joints and links).
#include <gtest/gtest.h>

#include <vector>

#include "sim_host/lockstep_runner.h"
#include "sim_host/sim_options.h"

namespace fw::sim {
namespace {

int Parse(std::vector<const char*> args, SimOptions* o, std::string* error) {
  args.insert(args.begin(), "sim");
  std::string help;
  return ParseSimArgs(static_cast<int>(args.size()), args.data(), o, error, &help);
}

TEST(ModelErrorOptions, ParsesRepeatableOffsetsMassAndTheSwitch) {
  SimOptions o;
  std::string e;
  ASSERT_EQ(Parse({"--scenario", "stand", "--torque-offset", "l_leg_kny=10", "--torque-offset", "r_leg_kny=-2.5",
                   "--torque-sensor-offset", "l_leg_kny=-10", "--mass-add", "l_hand=1.75", "--mass-add=r_hand=-0.1",
                   "--model-error-comp", "on", "--model-error-comp-start", "7.2"},
                  &o, &e),
            0)
      << e;
  const ModelErrorOptions& m = o.model_error;
  ASSERT_EQ(m.command_offsets.size(), 2u);
  EXPECT_EQ(m.command_offsets[0].joint, "l_leg_kny");
  EXPECT_EQ(m.command_offsets[0].tau_Nm, 10.0);
  EXPECT_EQ(m.command_offsets[1].tau_Nm, -2.5);
  ASSERT_EQ(m.sensor_offsets.size(), 1u);
  EXPECT_EQ(m.sensor_offsets[0].tau_Nm, -10.0);
  ASSERT_EQ(m.mass_adds.size(), 2u);
  EXPECT_EQ(m.mass_adds[0].link, "l_hand");
  EXPECT_EQ(m.mass_adds[1].mass_kg, -0.1);
  EXPECT_TRUE(m.compensation);
  EXPECT_EQ(m.compensation_start_s, 7.2);

  SimOptions d;
  ASSERT_EQ(Parse({}, &d, &e), 0);
  EXPECT_FALSE(d.model_error.compensation) << "off by default";
  EXPECT_TRUE(d.model_error.command_offsets.empty());
}

TEST(ModelErrorOptions, BadValuesAreRejectedNamingTheInput) {
  struct Bad {
    std::vector<const char*> args;
    const char* must_contain;
  };
  const std::vector<Bad> bad = {
      {{"--torque-offset", "l_leg_kny=nan"}, "l_leg_kny=nan"},
      {{"--torque-offset", "l_leg_kny=inf"}, "--torque-offset"},
      {{"--torque-offset", "l_leg_kny"}, "'l_leg_kny'"},
      {{"--torque-offset", "=3"}, "'=3'"},
      {{"--torque-offset", "l_leg_kny=1e9"}, "1e9"},
      {{"--torque-sensor-offset", "l_leg_kny=ten"}, "--torque-sensor-offset: expected NAME=VALUE"},
      {{"--mass-add", "l_hand=1e300"}, "--mass-add"},
      {{"--model-error-comp", "yes"}, "yes"},
      {{"--model-error-comp", "on", "--model-error-comp-start", "-1"}, "--model-error-comp-start"},
      {{"--model-error-comp-start", "3"}, "needs --model-error-comp on"},
  };
  for (const Bad& b : bad) {
    SimOptions o;
    std::string e;
    EXPECT_EQ(Parse(b.args, &o, &e), -1) << b.args[1];
    EXPECT_NE(e.find(b.must_contain), std::string::npos) << e;
  }
}

TEST(ModelErrorOptions, UnknownJointsAndLinksFailInitAsBadUsage) {
  struct Bad {
    std::vector<const char*> args;
    const char* must_contain;
  };
  const std::vector<Bad> bad = {
      {{"--torque-offset", "l_leg_knee=10"}, "--torque-offset: no moving joint 'l_leg_knee'"},
      {{"--torque-sensor-offset", "nope=1"}, "--torque-sensor-offset: no moving joint 'nope'"},
      {{"--mass-add", "l_hnd=1"}, "--mass-add: no link 'l_hnd'"},
      {{"--mass-add", "l_hand=-0.6"}, "the result must keep at least 1 g"},
      {{"--mass-add", "l_sole=1"}, "a frame has no mass"},
  };
  for (const Bad& b : bad) {
    SimOptions o;
    std::string e;
    std::vector<const char*> args = b.args;
    args.push_back("--duration");
    args.push_back("0.01");
    ASSERT_EQ(Parse(args, &o, &e), 0) << e;
    LockstepRunner r;
    EXPECT_FALSE(r.Init(o, &e)) << b.args[1];
    EXPECT_TRUE(r.init_usage_error());
    EXPECT_NE(e.find(b.must_contain), std::string::npos) << e;
  }
  SimOptions o;
  std::string e;
  ASSERT_EQ(Parse({"--torque-offset", "l_leg_kny=10", "--mass-add", "l_hand=1.75", "--duration", "0.01"}, &o, &e), 0);
  LockstepRunner r;
  EXPECT_TRUE(r.Init(o, &e)) << e;
  EXPECT_NEAR(r.robot().links()[static_cast<std::size_t>(r.robot().FindLink("l_hand"))].mass_kg, 0.5839 + 1.75, 1e-12);
}

}  // namespace
}  // namespace fw::sim
