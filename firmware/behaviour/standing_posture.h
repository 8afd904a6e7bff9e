// standing_posture.h: the robot's nominal standing posture and hold gains, built from the
// generated robot model (joint order, limits, torque limits) for the hold-posture behaviour.
#pragma once

#include <array>

#include "firmware/behaviour/hold_posture.h"
#include "firmware/wbc/id_sizes.h"
#include "hal/status.h"

namespace fw::behaviour {

// Fills *config for fw::RobotModel (gen/robot_model.h):
//  - nominal posture: a knee-bent stance with level soles (hip pitch -0.35, knee 0.7, ankle
//    pitch -0.35 rad) and the arms down beside the body with the elbows bent forward, by joint
//    name for the Atlas v5 joint set; other joints 0; every value clamped to 0.05 rad inside
//    its limits;
//  - gains from each joint's torque limit: kp = effort / 0.125 rad (the limit is reached at
//    0.125 rad of error), kd = kp * 0.0125 s; 400 N m/rad and 5 N m s/rad where the URDF gives no effort.
//    (Tuned in the ODE simulation: at these gains Atlas v5 stands with the pelvis within 5 mm.)
//  - ramp 1 s.
// kCapacityExceeded when the model has more than hal::kMaxJoints joints.
Status MakeStandingHoldConfig(HoldPostureConfig* config);

// The whole-body controller's joint posture task at the standing posture (what the standing
// balance and walking hold): every joint's target is its nominal standing angle, and every joint
// but the legs' (whose motion follows the feet and the CoM) is tracked. Status as above.
Status MakeStandingPostureTask(wbc::JointVec* posture_rad, std::array<bool, wbc::kNumJoints>* tracked);

}  // namespace fw::behaviour
