// operator_target.h: what the operator channel drives, as an interface: the robot's walking and
// manipulation commands, the hold used by the safety stops, the restart after an e-stop reset,
// and the summary the status reports. controller_target.h implements it over the controller.
#pragma once

#include "firmware/operator/operator_message.h"
#include "firmware/walking/motion_command.h"
#include "hal/status.h"

namespace fw::op {

class OperatorTarget {
 public:
  // A walking command (the controller validates and saturates it: walking/motion_command.h).
  // kOk, kNotReady (not walking or not in whole-body control), kInvalidInput (check says why).
  virtual Status Walk(const walking::MotionCommand& command, walking::CommandCheck* check) = 0;
  // One hand to a palm pose (manipulation's own validation). kOk, kNotReady, kInvalidInput.
  virtual Status Reach(const ReachTarget& target, double t_s) = 0;
  // The safe stop short of damping: a walking robot finishes its step and stands, a reaching
  // robot holds its hands where they are; standing: nothing to do. kOk or the behaviour's status.
  virtual Status HoldStill(double t_s) = 0;
  // After an e-stop reset: back to the start-up mode (the hold posture from the measured one).
  virtual void Restart() = 0;
  // Controller mode, behaviour, walking mode and the estimate summary into *report.
  virtual void Summarise(StatusReport* report) const = 0;

 protected:
  OperatorTarget() = default;
  OperatorTarget(const OperatorTarget&) = default;
  OperatorTarget& operator=(const OperatorTarget&) = default;
  ~OperatorTarget() = default;
};

}  // namespace fw::op
