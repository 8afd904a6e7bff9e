// faults.h: the fault switches of a simulated device, settable at run time: on the wire (silent,
// frames dropped or corrupted at a rate) and, for sensors, in the value (NaN, stuck, clamped).
// Bus-off is a bus matter (hal::sim::SimCanNetwork::SetBusOff), not a device one.
#pragma once

#include <cstdint>

#include "hal/can_frame.h"
#include "sim_host/rng.h"

namespace fw::sim::devices {

struct WireFaults {
  bool silent = false;        // sends nothing (an actuator still obeys what it receives)
  double drop_rate = 0.0;     // each frame it would send is lost with this probability, [0, 1]
  double corrupt_rate = 0.0;  // each frame it sends has one payload bit flipped with this
                              // probability, [0, 1] (an error the bus CRC did not catch)
};

// What a faulty sensor measures. kNaN: every value is NaN (the codec then sends what it defines
// for non-finite values: zeros with the valid bit clear); kStuck: the values of the last sample
// before the fault, with the sequence number and sample time still advancing; kClamp: every
// rate, acceleration, force and torque at the full scale of its field in the sign of the true
// value, with the clamped status bits set (a railed sensor).
enum class SensorValueFault : std::uint8_t { kNone, kNaN, kStuck, kClamp };

struct SensorFaults {
  WireFaults wire;
  SensorValueFault value = SensorValueFault::kNone;
};

// True for rates in [0, 1] (NaN is not).
bool ValidWireFaults(const WireFaults& faults);

// Counts of what the wire faults did to one device's frames.
struct WireFaultCounters {
  std::uint64_t silenced = 0;
  std::uint64_t dropped = 0;
  std::uint64_t corrupted = 0;
};

// The last stage of a device's transmitter: decides, with its own seeded generator, whether a
// frame leaves the device and whether a bit of it flips. The generator draws only while a rate
// is above 0, so a device without faults sends exactly what it did before faults existed.
class FaultyWire {
 public:
  explicit FaultyWire(std::uint64_t seed) : rng_(seed) {}
  // false (faults unchanged) for a rate outside [0, 1].
  bool Set(const WireFaults& faults);
  const WireFaults& faults() const { return faults_; }
  // false when the frame does not go out; may flip one bit of frame->data[0 .. len).
  bool Transmit(hal::CanFrame* frame);
  const WireFaultCounters& counters() const { return counters_; }

 private:
  WireFaults faults_;
  Rng rng_;
  WireFaultCounters counters_;
};

}  // namespace fw::sim::devices
