// terrain_test.cc: the scenario terrain has the geometry its options describe (heights probed
// with a vertical ray), and the robot stands at the start of every scenario.
#include "sim_host/terrain.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim_host/lockstep_runner.h"

namespace fw::sim {
namespace {

struct World {
  explicit World(const SimOptions& o) {
    std::string error;
    EXPECT_TRUE(RobotDescription::Load(DefaultUrdfPath(), &robot, &error)) << error;
    EXPECT_TRUE(world.Build(robot, WorldOptions{}, &error)) << error;
    BuildTerrain(o, o.seed, &world);
  }
  RobotDescription robot;
  OdeWorld world;
};

TEST(Terrain, FlatAndSpace) {
  SimOptions o;
  World flat(o);
  EXPECT_NEAR(flat.world.TerrainHeight(3.0, -1.0), 0.0, 1e-12);
  o.terrain = "space";
  World space(o);
  EXPECT_TRUE(std::isinf(space.world.TerrainHeight(0.0, 0.0)));
}

TEST(Terrain, SlopeRisesAtItsAngleFromItsStart) {
  SimOptions o;
  o.terrain = "slope";
  o.slope_deg = 12.0;
  o.slope_start_m = 1.5;
  o.slope_length_m = 3.0;
  World w(o);
  const double tan_a = std::tan(12.0 * M_PI / 180.0);
  EXPECT_NEAR(w.world.TerrainHeight(1.4, 0.0), 0.0, 1e-9) << "flat before the ramp";
  for (double d : {0.2, 1.0, 2.5}) EXPECT_NEAR(w.world.TerrainHeight(1.5 + d, 0.3), d * tan_a, 1e-9) << d;
  const double top = 3.0 * std::sin(12.0 * M_PI / 180.0);
  EXPECT_NEAR(w.world.TerrainHeight(1.5 + 3.0 * std::cos(12.0 * M_PI / 180.0) + 0.5, 0.0), top, 1e-9) << "plateau";
}

TEST(Terrain, StairsHaveTheirHeightAndDepth) {
  SimOptions o;
  o.terrain = "stairs";
  o.stair_height_m = 0.12;
  o.stair_depth_m = 0.25;
  o.stair_count = 4;
  o.stair_start_m = 1.0;
  World w(o);
  EXPECT_NEAR(w.world.TerrainHeight(0.9, 0.0), 0.0, 1e-12);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(w.world.TerrainHeight(1.0 + 0.25 * i + 0.1, 0.2), 0.12 * (i + 1), 1e-9) << "step " << i;
  }
  EXPECT_NEAR(w.world.TerrainHeight(1.0 + 0.75 + 0.9, 0.0), 0.48, 1e-9) << "the top step is 1 m deep";
}

TEST(Terrain, RobotStandsAtTheStartOfEveryScenario) {
  for (const std::string& name : {std::string("slope"), std::string("stairs"), std::string("blocks")}) {
    SimOptions o;
    o.terrain = name;
    o.duration_s = 1.0;
    LockstepRunner r;
    std::string error;
    ASSERT_TRUE(r.Init(o, &error)) << error;
    while (!r.finished()) r.Tick();
    EXPECT_LT(r.stats().max_pelvis_dev_m, 0.02) << name;
    EXPECT_EQ(r.stats().limit_hit_ticks, 0) << name;
    if (name == "blocks") {
      // The blocks have settled on the ground (none left floating above 0.6 block sizes).
      double highest = 0.0;
      for (double x = 0.5; x < 3.0; x += 0.02) {
        for (double y = -0.7; y < 0.7; y += 0.02) highest = std::max(highest, r.world().TerrainHeight(x, y));
      }
      EXPECT_GT(highest, 0.2 * 0.25 - 1e-3) << "blocks are there";
      EXPECT_LT(highest, 0.2 * 1.2) << "and lie flat or stacked, not flung up";
    }
  }
}

}  // namespace
}  // namespace fw::sim
