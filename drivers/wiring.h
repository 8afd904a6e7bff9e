// wiring.h: which bus and CAN id every actuator and sensor uses, the buses' bit rates, and the
// default wiring of the Atlas-class robot.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/mit_protocol.h"
#include "hal/can_frame.h"
#include "hal/can_timing.h"
#include "hal/status.h"

namespace fw::drivers {

// One bus. fd: devices on it use CAN FD frames, with bit-rate switch when data_bps > nominal.
struct BusConfig {
  const char* name = "";
  bool fd = false;
  hal::BusBitRates rates;
};

enum class DeviceKind : std::uint8_t { kActuator, kImu, kFootFt };

// One device. Actuators: `name` is the joint name of the robot description, `can_id` its MIT
// actuator id (1..255; the command frame's arbitration id and byte 0 of its reply), `ranges`
// its scaling. Sensors: `can_id` is the identifier of the frame they stream every cycle;
// `foot` says which sole an F/T sensor is under (hal::kLeftFoot / hal::kRightFoot).
struct DeviceWiring {
  const char* name = "";
  DeviceKind kind = DeviceKind::kActuator;
  hal::BusId bus = 0;
  std::uint16_t can_id = 0;
  MitRanges ranges;
  std::uint8_t foot = 0;
};

struct Wiring {
  std::span<const BusConfig> buses;
  std::span<const DeviceWiring> devices;
  // Arbitration id of every actuator reply (the mini-cheetah convention: the host id, 0);
  // the reply's byte 0 says which actuator sent it.
  std::uint16_t reply_id = 0;
};

// The default wiring: five CAN FD buses (1 Mbit/s arbitration, 8 Mbit/s data), one per limb
// chain plus the torso, for the 30 actuated joints of the Atlas v5 joint set, the pelvis IMU and
// the two foot F/T sensors. Worst-case load at 1 kHz: 62-66 % on the limb buses, 44 % on the
// torso bus (tools/bus_load; reasoning in drivers/README.md).
const Wiring& DefaultWiring();
// Default control (bus cycle) rate for which DefaultWiring is dimensioned, Hz.
inline constexpr double kDefaultCycleRate_Hz = 1000.0;

// kOk, or kInvalidInput when a device names a missing bus, an actuator id is 0 or > 255 or
// equals reply_id, two frames on one bus share an identifier, a sensor sits on a classic bus
// (its frame is longer than 8 bytes), a bus has a zero rate, or there are more than
// hal::kMaxBuses buses.
Status ValidateWiring(const Wiring& wiring);
// Index of the device with this name and kind, or -1.
int FindDevice(const Wiring& wiring, const char* name, DeviceKind kind);

// A frame shaped for `bus`: FD (+BRS when the data rate is higher) or classic, 11-bit id.
hal::CanFrame FrameForBus(const BusConfig& bus, std::uint32_t id, std::uint8_t len);

}  // namespace fw::drivers
