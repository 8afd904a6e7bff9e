// fault_schedule.cc: `sim --fault` windows on the simulated devices and buses.
#include "sim_host/fault_schedule.h"

#include <algorithm>
#include <cstring>

namespace fw::sim {
namespace {

bool IsSensorValueFault(FaultKind k) {
  return k == FaultKind::kSensorNan || k == FaultKind::kSensorStuck || k == FaultKind::kSensorClamp;
}

devices::SensorValueFault ValueFault(FaultKind k) {
  switch (k) {
    case FaultKind::kSensorNan: return devices::SensorValueFault::kNaN;
    case FaultKind::kSensorStuck: return devices::SensorValueFault::kStuck;
    case FaultKind::kSensorClamp: return devices::SensorValueFault::kClamp;
    default: return devices::SensorValueFault::kNone;
  }
}

template <class Device>
int FindSensor(const std::vector<Device>& list, const std::string& name) {
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (name == list[i].wiring().name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

bool FaultSchedule::Init(const std::vector<FaultSpec>& faults, const drivers::Wiring& wiring,
                         devices::DeviceSet* devices, hal::sim::SimCanNetwork* network, std::string* error) {
  entries_.clear();
  devices_ = devices;
  network_ = network;
  switches_ = 0;
  for (const FaultSpec& f : faults) {
    Entry e;
    e.spec = f;
    const std::string what = std::string("--fault ") + FaultKindName(f.kind) + " target=" + f.target + ": ";
    int index = -1;
    if (f.kind == FaultKind::kBusOff) {
      for (std::size_t b = 0; b < wiring.buses.size(); ++b) {
        if (f.target == wiring.buses[b].name) index = static_cast<int>(b);
      }
      if (index < 0) {
        std::string names;
        for (const drivers::BusConfig& b : wiring.buses) names += std::string(names.empty() ? "" : ", ") + b.name;
        *error = what + "no such bus (the configuration's buses: " + names + ")";
        return false;
      }
      e.target = TargetKind::kBus;
    } else if ((index = FindSensor(devices->imus(), f.target)) >= 0) {
      e.target = TargetKind::kImu;
    } else if ((index = FindSensor(devices->feet(), f.target)) >= 0) {
      e.target = TargetKind::kFoot;
    } else if ((index = devices->FindActuator(f.target.c_str())) >= 0) {
      e.target = TargetKind::kActuator;
      if (IsSensorValueFault(f.kind)) {
        *error = what + "an actuator has no sensor values to fault (use silent, drop or corrupt)";
        return false;
      }
    } else {
      *error = what + "no such device (a joint's actuator, or a sensor: the configuration's imu and ft lines)";
      return false;
    }
    e.index = static_cast<std::size_t>(index);
    entries_.push_back(e);
  }
  return true;
}

void FaultSchedule::Update(double t_s) {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    Entry& e = entries_[i];
    const bool on = t_s >= e.spec.t_s && (e.spec.dur_s < 0.0 || t_s < e.spec.t_s + e.spec.dur_s);
    if (on == e.on) continue;
    e.on = on;
    ++switches_;
    Apply(e.target, e.index);
  }
}

int FaultSchedule::active() const {
  return static_cast<int>(std::count_if(entries_.begin(), entries_.end(), [](const Entry& e) { return e.on; }));
}

void FaultSchedule::Apply(TargetKind target, std::size_t index) {
  bool bus_off = false;
  devices::SensorFaults faults;
  for (const Entry& e : entries_) {
    if (!e.on || e.target != target || e.index != index) continue;
    switch (e.spec.kind) {
      case FaultKind::kBusOff: bus_off = true; break;
      case FaultKind::kSilent: faults.wire.silent = true; break;
      case FaultKind::kDrop: faults.wire.drop_rate = std::max(faults.wire.drop_rate, e.spec.rate); break;
      case FaultKind::kCorrupt: faults.wire.corrupt_rate = std::max(faults.wire.corrupt_rate, e.spec.rate); break;
      default: faults.value = ValueFault(e.spec.kind); break;
    }
  }
  // The rates were checked in [0, 1] when parsed, so the devices accept them.
  switch (target) {
    case TargetKind::kBus:
      IgnoreStatus(network_->SetBusOff(static_cast<hal::BusId>(index), bus_off), "the bus id was resolved in Init");
      break;
    case TargetKind::kActuator: (void)devices_->actuators()[index].SetFaults(faults.wire); break;
    case TargetKind::kImu: (void)devices_->imus()[index].SetFaults(faults); break;
    case TargetKind::kFoot: (void)devices_->feet()[index].SetFaults(faults); break;
  }
}

}  // namespace fw::sim
