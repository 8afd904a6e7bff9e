// hold_posture_controller.cc: the standing hold as the robot loop's controller.
#include "firmware/app/hold_posture_controller.h"

#include "firmware/behaviour/standing_posture.h"

namespace fw::app {

Status HoldPostureController::Configure() {
  const Status s = behaviour::MakeStandingHoldConfig(&config_);
  if (s != Status::kOk) return s;
  return hold_.Configure(config_);
}

}  // namespace fw::app
