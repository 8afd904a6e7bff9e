// replay_writer.h: `sim --replay-out FILE`: the replay file the 3D viewer (tools/viewer/) plays:
// the robot's collision geometry, the terrain, and per logged row every link pose, the foot
// contact forces, CoM, its ground projection, CoP, the footstep target, the --push forces acting
// and the phase.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "sim_host/lockstep_runner.h"

namespace fw::sim {

// The file is one JSON object (format "fw-replay", version 1; tools/viewer/README.md describes
// every key). Frames are written as the run goes, at the CSV log's rate (every
// round(rate / log_rate) ticks, t = 0 first), with positions rounded to 0.1 mm, quaternion
// components to 1e-4 and forces to 0.1 N: a 10 s run at 200 rows/s is about 2 MB.
class ReplayWriter {
 public:
  ReplayWriter() = default;
  ~ReplayWriter();
  ReplayWriter(const ReplayWriter&) = delete;
  ReplayWriter& operator=(const ReplayWriter&) = delete;

  // Opens (truncates) path, writes the header and the frame of the runner's current state
  // (after a successful Init: t = 0). false with *error when the file cannot be written.
  bool Open(const std::string& path, const LockstepRunner& runner, const SimOptions& options, std::string* error);
  bool is_open() const { return file_ != nullptr; }
  // After each runner.Tick(): writes a frame when this tick is a logged one.
  void AfterTick(const LockstepRunner& runner);
  // Writes the phase names, closes the JSON; false with *error when a write failed.
  bool Close(std::string* error);
  std::size_t frames() const { return frames_; }

 private:
  void Frame(const LockstepRunner& runner);
  int PhaseIndex(const std::string& phase);
  void Number(double v, int decimals);
  void Array(const double* v, int n, int decimals);

  std::FILE* file_ = nullptr;
  std::string path_;
  int log_every_ = 1;
  std::vector<int> links_;          // description links drawn (those with collision shapes)
  std::vector<int> moving_pieces_;  // indices of TerrainPieces() that move
  int sole_link_[2] = {-1, -1};
  std::vector<PushSpec> pushes_;  // --push, with the pushed link
  std::vector<int> push_links_;
  double tick_s_ = 0.0;
  Vec2 controller_world_offset_m_ = Vec2::Zero();  // plant xy of the controller's world origin
  std::vector<std::string> phases_;
  std::size_t frames_ = 0;
};

}  // namespace fw::sim
