// device_set.cc: routing and ticking the simulated devices of a robot's buses.
#include "sim_host/devices/device_set.h"

#include <cstring>

namespace fw::sim::devices {

DeviceSet::DeviceSet(std::size_t num_buses)
    : actuator_by_id_(num_buses, std::vector<int>(hal::kCanStdIdMask + 1, -1)),
      id_taken_(num_buses, std::vector<bool>(hal::kCanStdIdMask + 1, false)),
      outboxes_(num_buses),
      rx_(kReceiveBatch) {}

std::string DeviceSet::CheckFrameId(hal::BusId bus, std::uint16_t can_id) const {
  if (bus >= outboxes_.size())
    return "bus " + std::to_string(bus) + " is not one of the set's " +
           std::to_string(outboxes_.size()) + " buses";
  if (can_id > hal::kCanStdIdMask)
    return "CAN id " + std::to_string(can_id) + " is not an 11-bit id";
  if (id_taken_[bus][can_id])
    return "CAN id " + std::to_string(can_id) + " is taken on bus " + std::to_string(bus);
  return "";
}

std::string DeviceSet::AddActuator(const MitActuatorConfig& config, JointPlant* plant) {
  std::string why = CheckMitActuatorConfig(config);
  if (why.empty()) why = CheckFrameId(config.wiring.bus, config.wiring.can_id);
  if (why.empty() && plant == nullptr) why = "no joint plant";
  if (!why.empty()) return std::string("actuator ") + config.wiring.name + ": " + why;
  id_taken_[config.wiring.bus][config.wiring.can_id] = true;
  actuator_by_id_[config.wiring.bus][config.wiring.can_id] = static_cast<int>(actuators_.size());
  actuators_.emplace_back(config, plant);
  return "";
}

bool DeviceSet::Deliver(hal::BusId bus, const hal::CanFrame& frame) {
  const int a = bus < actuator_by_id_.size() && !frame.extended() && frame.id <= hal::kCanStdIdMask
                    ? actuator_by_id_[bus][frame.id]
                    : -1;
  if (a < 0) {
    ++foreign_frames_;
    return false;
  }
  actuators_[static_cast<std::size_t>(a)].Receive(frame);
  return true;
}

void DeviceSet::ReceiveFrom(std::span<hal::CanBus* const> buses) {
  for (std::size_t b = 0; b < buses.size() && b < outboxes_.size(); ++b) {
    for (int batch = 0; batch < kReceiveBatches; ++batch) {
      const hal::IoResult r = buses[b]->Receive(rx_);
      for (std::size_t k = 0; k < r.count; ++k) Deliver(static_cast<hal::BusId>(b), rx_[k]);
      if (r.count < rx_.size()) break;
    }
  }
}

void DeviceSet::BeginTick() {
  for (MitActuator& a : actuators_) a.BeginTick();
  for (ImuDevice& i : imus_) i.BeginTick();
  for (FootFtDevice& f : feet_) f.BeginTick();
}

void DeviceSet::BeforeStep(double h_s) {
  for (MitActuator& a : actuators_) a.BeforeStep(h_s);
}

void DeviceSet::AfterStep() {
  for (MitActuator& a : actuators_) a.AfterStep();
  for (ImuDevice& i : imus_) i.AfterStep();
  for (FootFtDevice& f : feet_) f.AfterStep();
}

void DeviceSet::Emit(hal::TimeNs t_ns, double tick_dt_s) {
  for (FrameOutbox& o : outboxes_) o.Clear();
  for (MitActuator& a : actuators_) a.Reply(tick_dt_s, &outboxes_[a.wiring().bus]);
  hal::CanFrame f;
  for (ImuDevice& i : imus_) {
    if (i.Sample(t_ns, tick_dt_s, &f)) outboxes_[i.wiring().bus].Push(f);
  }
  for (FootFtDevice& ft : feet_) {
    if (ft.Sample(t_ns, &f)) outboxes_[ft.wiring().bus].Push(f);
  }
}

void DeviceSet::SendTo(hal::TimeNs t_ns, double tick_dt_s, std::span<hal::CanBus* const> buses) {
  Emit(t_ns, tick_dt_s);
  for (std::size_t b = 0; b < buses.size() && b < outboxes_.size(); ++b) {
    // A full bus queue loses the rest, as a real transmit queue would; the firmware sees them
    // missing.
    IgnoreStatus(buses[b]->Send(outboxes_[b].frames()).status, "the firmware sees lost frames as missing");
  }
}

int DeviceSet::FindActuator(const char* joint) const {
  for (std::size_t i = 0; i < actuators_.size(); ++i) {
    if (std::strcmp(actuators_[i].wiring().name, joint) == 0) return static_cast<int>(i);
  }
  return -1;
}

MitActuator* DeviceSet::ActuatorAt(hal::BusId bus, std::uint32_t can_id) {
  if (bus >= actuator_by_id_.size() || can_id > hal::kCanStdIdMask) return nullptr;
  const int a = actuator_by_id_[bus][can_id];
  return a < 0 ? nullptr : &actuators_[static_cast<std::size_t>(a)];
}

}  // namespace fw::sim::devices
