// standing_configuration.h: the robot standing upright in its nominal posture with the pelvis
// 0.9 m above the world origin, as a configuration vector (the manipulation tests' start).
#pragma once

#include "firmware/behaviour/standing_posture.h"
#include "firmware/model/configuration.h"
#include "firmware/model/robot.h"
#include "firmware/wbc/id_sizes.h"

namespace fw::manipulation {

inline Vec<RobotModel::kNq> StandingConfiguration() {
  behaviour::HoldPostureConfig hold;
  IgnoreStatus(behaviour::MakeStandingHoldConfig(&hold), "the robot model fits the hold posture's capacity");
  Vec<RobotModel::kNq> q = model::NeutralConfiguration<RobotModel>();
  for (int j = 0; j < wbc::kNumJoints; ++j) q(7 + j) = hold.q_nominal_rad[static_cast<std::size_t>(j)];
  q(2) = 0.9;
  return q;
}

}  // namespace fw::manipulation
