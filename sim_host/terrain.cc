// terrain.cc: scenario terrain.
#include "sim_host/terrain.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim_host/rng.h"

namespace fw::sim {

void BuildTerrain(const SimOptions& o, std::uint64_t seed, OdeWorld* world) {
  if (o.terrain == "space") return;
  world->AddGroundPlane();
  if (o.terrain == "slope") {
    const double a = o.slope_deg * M_PI / 180.0;
    const double thickness = 0.5;
    const Vec3 dir(std::cos(a), 0.0, std::sin(a));    // along the ramp surface
    const Vec3 normal(-std::sin(a), 0.0, std::cos(a));
    const Vec3 top_start(o.slope_start_m, 0.0, 0.0);
    const Vec3 top_center = top_start + 0.5 * o.slope_length_m * dir;
    const Mat3 rot = Eigen::AngleAxisd(-a, Vec3::UnitY()).toRotationMatrix();  // maps x onto dir
    world->AddStaticBox(top_center - 0.5 * thickness * normal, rot, Vec3(o.slope_length_m, 4.0, thickness));
    const Vec3 top_end = top_start + o.slope_length_m * dir;
    if (top_end.z() > 0.0) {
      const double plateau = 2.0;
      world->AddStaticBox(Vec3(top_end.x() + 0.5 * plateau, 0.0, 0.5 * top_end.z()), Mat3::Identity(),
                          Vec3(plateau, 4.0, top_end.z()));
    }
  } else if (o.terrain == "stairs") {
    for (int i = 0; i < o.stair_count; ++i) {
      const double height = (i + 1) * o.stair_height_m;
      const double depth = i + 1 == o.stair_count ? 1.0 : o.stair_depth_m;
      const double x0 = o.stair_start_m + i * o.stair_depth_m;
      world->AddStaticBox(Vec3(x0 + 0.5 * depth, 0.0, 0.5 * height), Mat3::Identity(), Vec3(depth, 2.0, height));
    }
  } else if (o.terrain == "blocks") {
    // Cells 1.8 block sizes apart with +-0.15 jitter, so no two blocks of a layer overlap even
    // rotated (diagonal 1.41); cells are shuffled, and further layers are dropped from above.
    Rng rng(seed ^ 0xB10C5ull);
    const double pitch = 1.8 * o.block_size_m;
    const int nx = std::max(1, static_cast<int>(2.0 / pitch) + 1);
    const int ny = std::max(1, static_cast<int>(1.0 / pitch) + 1);
    std::vector<int> cells(static_cast<std::size_t>(nx * ny));
    for (std::size_t i = 0; i < cells.size(); ++i) cells[i] = static_cast<int>(i);
    for (std::size_t i = cells.size(); i > 1; --i) {
      const std::size_t j = static_cast<std::size_t>(rng.Next() % i);
      std::swap(cells[i - 1], cells[j]);
    }
    for (int i = 0; i < o.block_count; ++i) {
      const int cell = cells[static_cast<std::size_t>(i) % cells.size()];
      const int layer = i / static_cast<int>(cells.size());
      const double h = o.block_size_m * rng.Uniform(0.25, 0.5);
      const double x = 0.6 + (cell % nx) * pitch + rng.Uniform(-0.15, 0.15) * o.block_size_m;
      const double y = -0.5 + (cell / nx) * pitch + rng.Uniform(-0.15, 0.15) * o.block_size_m;
      const double yaw = rng.Uniform(-M_PI, M_PI);
      const double z = 0.5 * h + 0.001 + layer * 0.6 * o.block_size_m;
      world->AddDynamicBox(Vec3(x, y, z), Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix(),
                           Vec3(o.block_size_m, o.block_size_m, h), o.block_mass_kg);
    }
  }
}

}  // namespace fw::sim
