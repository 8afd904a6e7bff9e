// faults.cc: the wire fault stage of a simulated device.
#include "sim_host/devices/faults.h"

namespace fw::sim::devices {

bool ValidWireFaults(const WireFaults& f) {
  return f.drop_rate >= 0.0 && f.drop_rate <= 1.0 && f.corrupt_rate >= 0.0 && f.corrupt_rate <= 1.0;
}

bool FaultyWire::Set(const WireFaults& faults) {
  if (!ValidWireFaults(faults)) return false;
  faults_ = faults;
  return true;
}

bool FaultyWire::Transmit(hal::CanFrame* frame) {
  if (faults_.silent) {
    ++counters_.silenced;
    return false;
  }
  if (faults_.drop_rate > 0.0 && rng_.Uniform() < faults_.drop_rate) {
    ++counters_.dropped;
    return false;
  }
  if (faults_.corrupt_rate > 0.0 && rng_.Uniform() < faults_.corrupt_rate && frame->len > 0) {
    const std::uint64_t bit = rng_.Next() % (8u * frame->len);
    frame->data[bit / 8] = static_cast<std::uint8_t>(frame->data[bit / 8] ^ (1u << (bit % 8)));
    ++counters_.corrupted;
  }
  return true;
}

}  // namespace fw::sim::devices
