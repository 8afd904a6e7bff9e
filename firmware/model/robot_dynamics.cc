// robot_dynamics.cc: the one instantiation of the dynamics for the build's robot (fw::RobotModel).
#include "firmware/model/robot.h"

template class fw::model::Dynamics<fw::RobotModel>;
