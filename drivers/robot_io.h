// robot_io.h: the controller side of all buses in one object: actuator bank plus sensor
// receivers, turning bus traffic into a SensorFrame and a CommandFrame into bus traffic.
#pragma once

#include <span>

#include "drivers/actuator_bank.h"
#include "drivers/sensor_receivers.h"
#include "hal/time.h"

namespace fw::drivers {

// Per tick: Receive(now, &sensors) -> controller -> Send(commands). Used unchanged by the host
// simulation (over hal/sim) and by the robot main (over hal/socketcan).
class RobotIo {
 public:
  // See ActuatorBank::Init and SensorReceivers::Init.
  Status Init(const Wiring& wiring, std::span<hal::CanBus* const> buses,
                      std::span<const char* const> joint_names);
  // Drains all buses, closes the cycle (freshness) and fills *out (t_ns = now_ns).
  // Status as ActuatorBank::ReceiveReplies; *out is filled in every case once Init succeeded.
  Status Receive(hal::TimeNs now_ns, hal::SensorFrame* out);
  Status Send(const hal::CommandFrame& commands) { return bank_.SendCommands(commands); }

  const ActuatorBank& bank() const { return bank_; }
  const SensorReceivers& sensors() const { return sensors_; }

 private:
  ActuatorBank bank_;
  SensorReceivers sensors_;
};

}  // namespace fw::drivers
