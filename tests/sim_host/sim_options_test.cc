// sim_options_test.cc: scenario, terrain and option parsing (CLI11), including pushes, mass
// scales, the deprecated terrain scenario names and errors.
#include "sim_host/sim_options.h"

#include <gtest/gtest.h>

#include <vector>

namespace fw::sim {
namespace {

int Parse(std::vector<const char*> args, SimOptions* o, std::string* error) {
  args.insert(args.begin(), "sim");
  std::string help;
  return ParseSimArgs(static_cast<int>(args.size()), args.data(), o, error, &help);
}

TEST(SimOptions, DefaultsAreTheDefaultScenario) {
  SimOptions o;
  std::string e;
  ASSERT_EQ(Parse({}, &o, &e), 0);
  EXPECT_EQ(o.scenario, "hold");
  EXPECT_EQ(o.terrain, "flat");
  EXPECT_DOUBLE_EQ(o.duration_s, 10.0);
  EXPECT_EQ(o.seed, 1u);
  EXPECT_TRUE(o.log_path.empty());
  EXPECT_FALSE(o.realtime);
  EXPECT_DOUBLE_EQ(o.rate_Hz, 1000.0);
  EXPECT_DOUBLE_EQ(o.gravity_mps2, 9.81);
}

TEST(SimOptions, ParsesScenarioOptionsInBothForms) {
  SimOptions o;
  std::string e;
  ASSERT_EQ(Parse({"--scenario", "stand", "--terrain", "stairs", "--duration=2.5", "--seed", "42", "--log", "x.csv", "--stair-height",
                   "0.12", "--stair-count=3", "--realtime", "--latency-ticks", "1"},
                  &o, &e),
            0)
      << e;
  EXPECT_EQ(o.scenario, "stand");
  EXPECT_EQ(o.terrain, "stairs");
  EXPECT_DOUBLE_EQ(o.duration_s, 2.5);
  EXPECT_EQ(o.seed, 42u);
  EXPECT_EQ(o.log_path, "x.csv");
  EXPECT_DOUBLE_EQ(o.stair_height_m, 0.12);
  EXPECT_EQ(o.stair_count, 3);
  EXPECT_TRUE(o.realtime);
  EXPECT_EQ(o.latency_ticks, 1);
}

TEST(SimOptions, SpaceTerrainHasNoGravityUnlessGiven) {
  SimOptions o;
  std::string e;
  ASSERT_EQ(Parse({"--terrain", "space"}, &o, &e), 0);
  EXPECT_EQ(o.gravity_mps2, 0.0);
  ASSERT_EQ(Parse({"--gravity", "1.62", "--terrain", "space"}, &o, &e), 0);
  EXPECT_DOUBLE_EQ(o.gravity_mps2, 1.62);
}

TEST(SimOptions, OldTerrainScenarioNamesMeanTheHoldPostureOnThatTerrain) {
  SimOptions o;
  std::string e;
  for (const char* t : {"flat", "slope", "stairs", "blocks", "space"}) {
    ASSERT_EQ(Parse({"--scenario", t}, &o, &e), 0) << e;
    EXPECT_EQ(o.scenario, "hold") << t;
    EXPECT_EQ(o.terrain, t);
  }
  EXPECT_EQ(o.gravity_mps2, 0.0) << "space, as before";
  // Both spellings at once are refused rather than guessed.
  EXPECT_EQ(Parse({"--scenario", "slope", "--terrain", "stairs"}, &o, &e), -1);
  EXPECT_NE(e.find("--scenario hold --terrain slope"), std::string::npos) << e;
  EXPECT_EQ(Parse({"--terrain", "moon"}, &o, &e), -1);
  EXPECT_NE(e.find("flat, slope, stairs, blocks, space"), std::string::npos) << e;
}

TEST(SimOptions, PushesAndMassScalesRepeat) {
  SimOptions o;
  std::string e;
  ASSERT_EQ(Parse({"--push", "t=2.0,body=pelvis,fx=0,fy=200,fz=0,dur=0.1", "--push", "t=3,fz=-50,body=utorso",
                   "--mass-scale", "r_hand=1.5", "--mass-scale", "l_foot=0.9"},
                  &o, &e),
            0)
      << e;
  ASSERT_EQ(o.pushes.size(), 2u);
  EXPECT_DOUBLE_EQ(o.pushes[0].t_s, 2.0);
  EXPECT_EQ(o.pushes[0].body, "pelvis");
  EXPECT_DOUBLE_EQ(o.pushes[0].force_N.y(), 200.0);
  EXPECT_DOUBLE_EQ(o.pushes[0].dur_s, 0.1);
  EXPECT_EQ(o.pushes[1].body, "utorso");
  EXPECT_DOUBLE_EQ(o.pushes[1].force_N.z(), -50.0);
  EXPECT_DOUBLE_EQ(o.pushes[1].dur_s, 0.1) << "default duration";
  ASSERT_EQ(o.mass_scales.size(), 2u);
  EXPECT_EQ(o.mass_scales[0].link, "r_hand");
  EXPECT_DOUBLE_EQ(o.mass_scales[0].factor, 1.5);
  EXPECT_DOUBLE_EQ(o.mass_scales[1].factor, 0.9);
}

TEST(SimOptions, ErrorsNameTheOptionAndTheValue) {
  SimOptions o;
  std::string e;
  EXPECT_EQ(Parse({"--bogus"}, &o, &e), -1);
  EXPECT_NE(e.find("--bogus"), std::string::npos) << e;
  EXPECT_NE(e.find("sim --help"), std::string::npos) << e;
  EXPECT_EQ(Parse({"--duration", "abc"}, &o, &e), -1);
  EXPECT_NE(e.find("--duration"), std::string::npos) << e;
  EXPECT_NE(e.find("'abc'"), std::string::npos) << e;
  EXPECT_EQ(Parse({"--duration", "-1"}, &o, &e), -1);
  EXPECT_EQ(Parse({"--scenario", "moon"}, &o, &e), -1);
  EXPECT_NE(e.find("moon"), std::string::npos) << e;
  EXPECT_EQ(Parse({"--seed"}, &o, &e), -1);
  EXPECT_NE(e.find("--seed"), std::string::npos) << e;
  for (const char* bad : {"-1", "abc", "1.5", "99999999999999999999999"}) {
    EXPECT_EQ(Parse({"--seed", bad}, &o, &e), -1) << bad;
  }
  EXPECT_EQ(Parse({"--duration", "nan"}, &o, &e), -1);
  EXPECT_EQ(Parse({"--duration", "inf"}, &o, &e), -1);
  EXPECT_EQ(Parse({"--stair-count", "2.5"}, &o, &e), -1);
  EXPECT_EQ(Parse({"--push", "body=pelvis,fy=10"}, &o, &e), -1) << "t is required";
  EXPECT_EQ(Parse({"--push", "t=1,fy=ten"}, &o, &e), -1);
  EXPECT_NE(e.find("'ten'"), std::string::npos) << e;
  EXPECT_EQ(Parse({"--push", "t=1,dur=0"}, &o, &e), -1);
  EXPECT_EQ(Parse({"--mass-scale", "r_hand"}, &o, &e), -1);
  EXPECT_EQ(Parse({"--mass-scale", "r_hand=-2"}, &o, &e), -1);
  EXPECT_EQ(Parse({"--actuator-law", "magic"}, &o, &e), -1);
}

TEST(SimOptions, HelpListsScenariosAndOptions) {
  SimOptions o;
  std::string e, help;
  const char* args[] = {"sim", "--help"};
  EXPECT_EQ(ParseSimArgs(2, args, &o, &e, &help), 1);
  for (const std::string& name : ScenarioNames()) EXPECT_NE(help.find("  " + name + " "), std::string::npos) << name;
  for (const std::string& name : TerrainNames()) EXPECT_NE(help.find("  " + name + " "), std::string::npos) << name;
  for (const char* opt : {"--scenario", "--terrain", "--config", "--duration", "--seed", "--log", "--push", "--mass-scale", "--realtime",
                          "--latency-ticks", "--sensor-noise", "--slope-deg", "--stair-height", "--block-count"}) {
    EXPECT_NE(help.find(opt), std::string::npos) << opt;
  }
}

TEST(SimOptions, LogRateIsCappedAtTheControlRate) {
  SimOptions o;
  std::string e;
  ASSERT_EQ(Parse({"--rate", "500", "--log-rate", "1000"}, &o, &e), 0);
  EXPECT_DOUBLE_EQ(o.log_rate_Hz, 500.0);
}

TEST(SimOptions, PhysicalInputsAreBoundedToWhatThePlantCanTake) {
  SimOptions o;
  std::string e;
  // ODE asserted on these (the reliability probe): refused with a message instead.
  EXPECT_EQ(Parse({"--push", "t=1,body=pelvis,fx=1e150"}, &o, &e), -1);
  EXPECT_NE(e.find("1e6 N"), std::string::npos) << e;
  EXPECT_EQ(Parse({"--mass-scale", "pelvis=1e300"}, &o, &e), -1);
  EXPECT_EQ(Parse({"--mass-scale", "pelvis=1e-9"}, &o, &e), -1);
  ASSERT_EQ(Parse({"--push", "t=1,body=pelvis,fx=1e6", "--mass-scale", "pelvis=1000"}, &o, &e), 0) << e;
  EXPECT_EQ(Parse({"--gravity", "-9.81"}, &o, &e), -1) << "gravity pulls down";
  EXPECT_EQ(Parse({"--log", "x", "--record", "x"}, &o, &e), -1);
  EXPECT_NE(e.find("same file"), std::string::npos) << e;
}

}  // namespace
}  // namespace fw::sim
