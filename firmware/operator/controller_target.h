// controller_target.h: the operator channel's target over the real controller: walking commands
// through Controller::SetMotionCommand (walking/motion_command.h validation and saturation),
// reaches through the manipulation behaviour's MoveHand (its own validation), the holds of the
// safety stops, the restart after an e-stop reset, and the status summary.
#pragma once

#include "firmware/controller/controller.h"
#include "firmware/operator/operator_target.h"

namespace fw::op {

class ControllerTarget final : public OperatorTarget {
 public:
  explicit ControllerTarget(controller::Controller* controller) : controller_(controller) {}

  Status Walk(const walking::MotionCommand& command, walking::CommandCheck* check) override;
  Status Reach(const ReachTarget& target, double t_s) override;
  // Walking: kStop (finish the step in progress, close the feet, stand). Manipulation: Stop (the
  // hands hold their current IK poses). Standing or before whole-body control: kOk, nothing.
  Status HoldStill(double t_s) override;
  void Restart() override { controller_->Reset(); }
  void Summarise(StatusReport* report) const override;

 private:
  controller::Controller* controller_;
  walking::MotionCommand stop_;  // a member: MotionCommand holds a 64-step list
};

}  // namespace fw::op
