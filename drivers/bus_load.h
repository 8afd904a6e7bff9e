// bus_load.h: worst-case load of every bus of a wiring at a given bus-cycle rate.
#pragma once

#include <array>
#include <cstdint>

#include "drivers/wiring.h"
#include "hal/can_frame.h"
#include "hal/status.h"
#include "hal/time.h"

namespace fw::drivers {

// Per cycle and bus: every actuator sends one 8-byte command and gets one 6-byte reply; every
// IMU streams one 24-byte frame and every F/T sensor one 16-byte frame. Frame times are the
// worst case of hal/can_timing.h (all stuff bits present).
struct BusLoad {
  std::uint16_t actuators = 0;
  std::uint16_t sensors = 0;
  std::uint16_t frames_per_cycle = 0;
  hal::TimeNs busy_ns_per_cycle = 0;
  double load = 0.0;  // busy time / cycle period (1.0 = saturated)
};

// Fills out[0 .. wiring.buses.size()); kInvalidInput for an invalid wiring or a rate <= 0.
Status ComputeBusLoad(const Wiring& wiring, double cycle_rate_Hz,
                              std::array<BusLoad, hal::kMaxBuses>* out);

}  // namespace fw::drivers
