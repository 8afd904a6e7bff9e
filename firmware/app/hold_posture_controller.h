// hold_posture_controller.h: the hold-posture behaviour (standing posture of the generated
// model) as the robot loop's controller.
#pragma once

#include "firmware/app/robot_runtime.h"
#include "firmware/behaviour/hold_posture.h"
#include "firmware/probe/tick_probe.h"

namespace fw::app {

class HoldPostureController final : public Controller {
 public:
  // Standing posture and gains from behaviour::MakeStandingHoldConfig. Status as that call and
  // HoldPosture::Configure.
  Status Configure();
  Status Step(const hal::SensorFrame& sensors, double t_s, hal::CommandFrame* out) override {
    const probe::Scope mark(probe::Component::kBehaviour);
    return hold_.Step(sensors, t_s, out);
  }
  void Reset() override { hold_.Reset(); }
  const behaviour::HoldPosture& behaviour() const { return hold_; }
  const behaviour::HoldPostureConfig& config() const { return config_; }

 private:
  behaviour::HoldPostureConfig config_;
  behaviour::HoldPosture hold_;
};

}  // namespace fw::app
