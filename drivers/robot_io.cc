// robot_io.cc: actuator bank + sensor receivers per tick.
#include "drivers/robot_io.h"

namespace fw::drivers {

Status RobotIo::Init(const Wiring& wiring, std::span<hal::CanBus* const> buses,
                             std::span<const char* const> joint_names) {
  const Status s = sensors_.Init(wiring);
  if (s != Status::kOk) return s;
  return bank_.Init(wiring, buses, joint_names);
}

Status RobotIo::Receive(hal::TimeNs now_ns, hal::SensorFrame* out) {
  const Status s = bank_.ReceiveReplies(&sensors_);
  if (s == Status::kNotReady) return s;
  sensors_.EndCycle();
  bank_.Fill(out);
  sensors_.Fill(out);
  out->t_ns = now_ns;
  return s;
}

}  // namespace fw::drivers
