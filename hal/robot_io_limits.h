// robot_io_limits.h: fixed capacities of the controller's sensor and command frames.
#pragma once

#include <cstddef>

namespace fw::hal {

// Most actuated joints a SensorFrame/CommandFrame carries. The robot's real count comes from
// its description (Atlas v5: 30); frames carry num_joints <= kMaxJoints.
inline constexpr std::size_t kMaxJoints = 40;
// Foot force/torque sensors: index 0 = left sole, 1 = right sole.
inline constexpr std::size_t kNumFeet = 2;
inline constexpr std::size_t kLeftFoot = 0;
inline constexpr std::size_t kRightFoot = 1;

}  // namespace fw::hal
