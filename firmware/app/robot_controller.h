// robot_controller.h: the controller the robot runs, named once for fw-robot, the replay runner,
// the timing tools and the benchmark mode (the narrow controller-step seam of issue 8).
//
// RobotController must be an fw::app::Controller (Step(sensors, t_s, out), Reset()) with
// `Status Configure()` that sets it up for the generated robot model. Today that is the
// hold-posture behaviour; when the full controller (estimator -> ID QP -> joint law) lands,
// point the alias at an adapter with the same three calls and everything replays and times it.
#pragma once

#include "firmware/app/hold_posture_controller.h"

namespace fw::app {

using RobotController = HoldPostureController;
inline constexpr const char* kRobotControllerName = "hold_posture";

}  // namespace fw::app
