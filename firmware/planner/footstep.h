// footstep.h: the footstep sequence the CoM planner takes as input (positions, yaw, timing).
#pragma once

#include <cstdint>

#include "firmware/core/fixed_vector.h"
#include "firmware/core/types.h"

namespace fw::planner {

enum class FootSide : std::uint8_t { kLeft, kRight };

// One planned foothold. The foot becomes the stance foot at touchdown_s and stays the stance foot
// until the next footstep's touchdown (single-support walking with an optional short CoP
// transfer, thesis 2.2 and 5.2.3).
struct Footstep {
  Vec3 pos_m = Vec3::Zero();  // sole centre in the world frame [m]; z is the ground height
  double yaw_rad = 0.0;       // foot heading about world z [rad] (kept for the lower levels)
  double touchdown_s = 0.0;   // time the foot touches down [s]; steps[0] is the current stance
  FootSide side = FootSide::kLeft;
};

// Capacity of one plan's footstep list: a three-footstep plan needs 4 entries (current stance
// plus three steps); 16 covers eight-second horizons at the thesis' 0.5 s cadence.
inline constexpr std::size_t kMaxFootsteps = 16;
using FootstepSequence = FixedVector<Footstep, kMaxFootsteps>;

}  // namespace fw::planner
