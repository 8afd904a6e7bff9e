// balance_options_test.cc: the simulation options of the whole-body scenarios: names, help and
// --force-comp.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sim_host/sim_options.h"

namespace fw::sim {
namespace {

int Parse(std::vector<const char*> args, SimOptions* o, std::string* e) {
  args.insert(args.begin(), "sim");
  std::string help;
  return ParseSimArgs(static_cast<int>(args.size()), args.data(), o, e, &help);
}

TEST(BalanceOptions, ScenariosAndCompensationSwitch) {
  SimOptions o;
  std::string e;
  for (const char* name : {"stand", "shift", "squat", "one_foot"}) {
    ASSERT_EQ(Parse({"--scenario", name}, &o, &e), 0) << e;
    EXPECT_TRUE(IsBalanceScenario(o.scenario));
    EXPECT_TRUE(o.force_compensation);
  }
  for (const char* name : {"hold", "flat", "slope", "stairs", "blocks", "space"}) EXPECT_FALSE(IsBalanceScenario(name));
  ASSERT_EQ(Parse({"--scenario", "stand", "--force-comp", "off"}, &o, &e), 0) << e;
  EXPECT_FALSE(o.force_compensation);
  ASSERT_EQ(Parse({"--force-comp=on"}, &o, &e), 0) << e;
  EXPECT_TRUE(o.force_compensation);
  EXPECT_EQ(Parse({"--force-comp", "maybe"}, &o, &e), -1);
  EXPECT_NE(e.find("--force-comp"), std::string::npos) << e;
  EXPECT_EQ(Parse({"--scenario", "stnad"}, &o, &e), -1);
  EXPECT_NE(e.find("one_foot"), std::string::npos) << "the message lists the scenarios: " << e;
  const std::string help = SimHelpText();
  for (const char* s : {"  stand ", "  shift ", "  squat ", "  one_foot ", "--force-comp"}) {
    EXPECT_NE(help.find(s), std::string::npos) << s;
  }
}

}  // namespace
}  // namespace fw::sim
