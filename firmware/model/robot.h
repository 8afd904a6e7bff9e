// robot.h: the robot this build is for (make ROBOT=...): its model type and dynamics workspace.
//
// fw::RobotModel comes from the generated header $(BUILD)/gen/robot_model.h (tools/model_gen);
// fw::RobotDynamics is compiled once, in firmware/model/robot_dynamics.cc.
#pragma once

#include "firmware/model/dynamics.h"
#include "gen/robot_model.h"

namespace fw {

using RobotDynamics = model::Dynamics<RobotModel>;

}  // namespace fw

extern template class fw::model::Dynamics<fw::RobotModel>;
