// fault_spec.h: `sim --fault` values: one device or bus fault over a time window of a run.
//
//   --fault t=T,kind=KIND,target=NAME[,dur=D][,rate=R]
//   kind   target                         what happens from t to t + dur (default: to the end)
//   bus_off   a bus (left_leg, torso, ...)   both sides of the bus move nothing (kBusOff)
//   silent    any device (a joint's actuator, imu, l_foot_ft, ...)  it sends nothing
//   drop      any device                  each frame it sends is lost with probability R (default 1)
//   corrupt   any device                  each frame it sends has a bit flipped with probability R
//   sensor_nan | sensor_stuck | sensor_clamp  a sensor (imu, l_foot_ft, r_foot_ft)
//             NaN values / the last values before the fault / every value at full scale
// Names are checked against the robot's configuration when the run starts (fault_schedule.h).
#pragma once

#include <string>

namespace fw::sim {

enum class FaultKind { kBusOff, kSilent, kDrop, kCorrupt, kSensorNan, kSensorStuck, kSensorClamp };
const char* FaultKindName(FaultKind kind);

struct FaultSpec {
  double t_s = 0.0;
  double dur_s = -1.0;  // < 0: to the end of the run
  FaultKind kind = FaultKind::kSilent;
  std::string target;
  double rate = 1.0;  // drop and corrupt: probability per frame, [0, 1]
};

// false with *error naming the field when the text is malformed or a value is out of range.
bool ParseFaultSpec(const std::string& text, FaultSpec* fault, std::string* error);

}  // namespace fw::sim
