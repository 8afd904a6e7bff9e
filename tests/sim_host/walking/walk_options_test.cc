// walk_options_test.cc: the walking options of `sim` and the footstep file reader: values reach
// the options, errors name the file and line.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "sim_host/sim_options.h"
#include "sim_host/walk_options.h"

namespace fw::sim {
namespace {

int Parse(std::vector<const char*> args, SimOptions* o, std::string* e) {
  args.insert(args.begin(), "sim");
  std::string help;
  return ParseSimArgs(static_cast<int>(args.size()), args.data(), o, e, &help);
}

std::string Write(const char* text) {
  char path[] = "/tmp/walk_options_XXXXXX";
  const int fd = mkstemp(path);
  close(fd);
  std::ofstream(path) << text;
  return path;
}

// --middle: off, placement, timing and all reach the options; flywheel is refused for the walk by
// name (built for standing), timing and all for standing, anything else with the accepted values.
TEST(WalkOptions, MiddleStrategies) {
  for (const char* m : {"off", "placement", "timing", "all"}) {
    SimOptions o;
    std::string e;
    ASSERT_EQ(Parse({"--scenario", "walk", "--middle", m}, &o, &e), 0) << m << ": " << e;
    EXPECT_EQ(o.walk.middle, m);
  }
  SimOptions o;
  std::string e;
  EXPECT_NE(Parse({"--scenario", "walk", "--middle", "flywheel"}, &o, &e), 0);
  EXPECT_NE(e.find("--middle flywheel: built for --scenario stand and one_foot only, not walk"), std::string::npos) << e;
  for (const char* m : {"timing", "all"}) {
    e.clear();
    EXPECT_NE(Parse({"--scenario", "stand", "--middle", m}, &o, &e), 0) << m;
    EXPECT_NE(e.find("built for --scenario walk only, not stand"), std::string::npos) << e;
  }
  e.clear();
  EXPECT_NE(Parse({"--scenario", "one_foot", "--middle", "placement"}, &o, &e), 0);
  EXPECT_NE(e.find("--middle placement: built for --scenario walk and stand only, not one_foot"), std::string::npos) << e;
  e.clear();
  EXPECT_NE(Parse({"--scenario", "walk", "--middle", "fast"}, &o, &e), 0);
  EXPECT_NE(e.find("needs off, placement, timing, all or flywheel, got 'fast'"), std::string::npos) << e;
}

TEST(WalkOptions, ValuesAndTerrainReachTheOptions) {
  SimOptions o;
  std::string e;
  ASSERT_EQ(Parse({"--scenario", "walk", "--walk-speed", "0.7", "--walk-lateral", "-0.1", "--walk-turn", "0.2",
                   "--step-time", "0.7", "--walk-distance", "12", "--planner", "lipm", "--value-function", "0.5",
                   "--terrain", "stairs"},
                  &o, &e),
            0)
      << e;
  EXPECT_EQ(o.scenario, "walk");
  EXPECT_TRUE(IsBalanceScenario(o.scenario));
  EXPECT_EQ(o.walk.speed_mps, 0.7);
  EXPECT_EQ(o.walk.lateral_mps, -0.1);
  EXPECT_EQ(o.walk.turn_radps, 0.2);
  EXPECT_EQ(o.walk.step_time_s, 0.7);
  EXPECT_EQ(o.walk.distance_m, 12.0);
  EXPECT_EQ(o.walk.planner, "lipm");
  EXPECT_EQ(o.walk.value_weight, 0.5);
  EXPECT_EQ(o.terrain, "stairs");
  SimOptions d;
  ASSERT_EQ(Parse({"--scenario", "stand"}, &d, &e), 0);
  EXPECT_EQ(d.terrain, "flat");
  EXPECT_EQ(Parse({"--planner", "pendulum"}, &d, &e), -1);
  EXPECT_NE(e.find("--planner"), std::string::npos);
  EXPECT_EQ(Parse({"--terrain", "moon"}, &d, &e), -1);
  EXPECT_NE(e.find("moon"), std::string::npos);
  EXPECT_EQ(Parse({"--walk-speed", "fast"}, &d, &e), -1);
}

TEST(FootstepFile, ReadsStepsCommentsAndDurations) {
  const std::string p = Write("# a walk\n\n0.3 0.1 0.0 0.05 left   # first\n0.6 -0.1 0.02 0 r 0.9\n");
  walking::FootstepList list;
  std::string e;
  ASSERT_TRUE(LoadFootstepFile(p, &list, &e)) << e;
  std::remove(p.c_str());
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0].pose.pos_m, Vec3(0.3, 0.1, 0.0));
  EXPECT_EQ(list[0].pose.yaw_rad, 0.05);
  EXPECT_EQ(list[0].side, walking::FootSide::kLeft);
  EXPECT_EQ(list[0].duration_s, 0.0);
  EXPECT_EQ(list[1].side, walking::FootSide::kRight);
  EXPECT_EQ(list[1].duration_s, 0.9);
}

TEST(FootstepFile, ErrorsNameFileAndLine) {
  struct Case {
    const char* text;
    const char* needle;
  } cases[] = {{"0.3 0.1 0 0 left\n0.6 -0.1 0 0\n", ":2: expected"},
               {"0.3 x 0 0 left\n", ":1: y is not a number"},
               {"0.3 0.1 0 0 middle\n", ":1: side must be left or right"},
               {"0.3 0.1 0 0 left 1s\n", ":1: duration is not a number"},
               {"# nothing\n", "no footsteps"}};
  for (const Case& k : cases) {
    const std::string p = Write(k.text);
    walking::FootstepList list;
    std::string e;
    EXPECT_FALSE(LoadFootstepFile(p, &list, &e)) << k.text;
    EXPECT_NE(e.find(p), std::string::npos) << e;
    EXPECT_NE(e.find(k.needle), std::string::npos) << e;
    std::remove(p.c_str());
  }
  walking::FootstepList list;
  std::string e;
  EXPECT_FALSE(LoadFootstepFile("/nonexistent/steps.txt", &list, &e));
  EXPECT_NE(e.find("/nonexistent/steps.txt: cannot open"), std::string::npos);
}

}  // namespace
}  // namespace fw::sim
