// bus_load.cc: worst-case per-bus load of a wiring.
#include "drivers/bus_load.h"

#include <cmath>

#include "drivers/foot_ft_codec.h"
#include "drivers/imu_codec.h"
#include "drivers/mit_protocol.h"
#include "hal/can_timing.h"

namespace fw::drivers {

Status ComputeBusLoad(const Wiring& w, double rate_Hz, std::array<BusLoad, hal::kMaxBuses>* out) {
  if (ValidateWiring(w) != Status::kOk || !(rate_Hz > 0.0) || !std::isfinite(rate_Hz)) {
    return Status::kInvalidInput;
  }
  *out = {};
  for (const DeviceWiring& d : w.devices) {
    const BusConfig& bus = w.buses[d.bus];
    BusLoad& load = (*out)[d.bus];
    if (d.kind == DeviceKind::kActuator) {
      ++load.actuators;
      load.frames_per_cycle += 2;
      load.busy_ns_per_cycle += hal::FrameBusTimeNs(FrameForBus(bus, d.can_id, kMitCommandLen), bus.rates);
      load.busy_ns_per_cycle += hal::FrameBusTimeNs(FrameForBus(bus, w.reply_id, kMitReplyLen), bus.rates);
    } else {
      ++load.sensors;
      ++load.frames_per_cycle;
      const std::uint8_t len = d.kind == DeviceKind::kImu ? kImuFrameLen : kFootFtFrameLen;
      load.busy_ns_per_cycle += hal::FrameBusTimeNs(FrameForBus(bus, d.can_id, len), bus.rates);
    }
  }
  for (std::size_t b = 0; b < w.buses.size(); ++b) {
    (*out)[b].load = static_cast<double>((*out)[b].busy_ns_per_cycle) * 1e-9 * rate_Hz;
  }
  return Status::kOk;
}

}  // namespace fw::drivers
