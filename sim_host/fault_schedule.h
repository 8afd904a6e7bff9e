// fault_schedule.h: the `sim --fault` windows of a run switched on and off on the simulated
// devices (sim_host/devices/) and buses (hal/sim/sim_can_network.h) at their times, so that
// every fault class reaches the firmware only through the wire.
#pragma once

#include <string>
#include <vector>

#include "drivers/wiring.h"
#include "hal/sim/sim_can_network.h"
#include "sim_host/devices/device_set.h"
#include "sim_host/fault_spec.h"

namespace fw::sim {

class FaultSchedule {
 public:
  // Resolves every target against the wiring (buses) and the devices. false with *error naming
  // the fault and what its target may be. `devices` and `network` must outlive this.
  bool Init(const std::vector<FaultSpec>& faults, const drivers::Wiring& wiring, devices::DeviceSet* devices,
            hal::sim::SimCanNetwork* network, std::string* error);
  // Run time t_s (s since the start): every fault is on for t in [t_s, t_s + dur_s). A target's
  // state is the union of its faults that are on (silent if any is; the largest drop and
  // corrupt rates; the last value fault); it is written only when it changes.
  void Update(double t_s);
  // How many faults are on now, and how many switches (on or off) happened so far.
  int active() const;
  int switches() const { return switches_; }

 private:
  enum class TargetKind { kBus, kActuator, kImu, kFoot };
  struct Entry {
    FaultSpec spec;
    TargetKind target = TargetKind::kBus;
    std::size_t index = 0;  // bus id, or index into the device list of its kind
    bool on = false;
  };
  void Apply(TargetKind target, std::size_t index);

  std::vector<Entry> entries_;
  devices::DeviceSet* devices_ = nullptr;
  hal::sim::SimCanNetwork* network_ = nullptr;
  int switches_ = 0;
};

}  // namespace fw::sim
