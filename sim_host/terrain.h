// terrain.h: the scenario's ground geometry (flat, slope, stairs, loose blocks, none).
#pragma once

#include "sim_host/ode_world.h"
#include "sim_host/sim_options.h"

namespace fw::sim {

// Adds the terrain of options.terrain to the world; the robot stands at the origin facing +x
// on flat ground, features start ahead of it. Blocks are placed from `seed`.
//   flat:   the plane z = 0
//   slope:  the plane, and a ramp rising at slope_deg from x = slope_start over slope_length
//           (a static box whose top face starts at height 0), then a level plateau of 2 m
//   stairs: the plane, and stair_count steps of stair_height rising from x = stair_start,
//           each stair_depth deep (solid boxes; the top step is 1 m deep)
//   blocks: the plane, and block_count loose boxes (edge block_size, heights 0.25..0.5 of
//           it, random yaw) on a jittered grid from x = 0.6 m, y = -0.5 m over about 2 x 1 m
//   space:  nothing
void BuildTerrain(const SimOptions& options, std::uint64_t seed, OdeWorld* world);

}  // namespace fw::sim
