// emulator.cc: the device side of the bench buses, with scheduled faults.
#include "tools/vcan_bench/emulator.h"

#include <array>

namespace fw::vcan_bench {

bool Emulator::Init(const app::RobotConfig& config, const std::vector<hal::CanBus*>& buses, double dt_s,
                    double robot_mass_kg, const FaultPlan& plan, ErrorInjector* injector, std::string* error) {
  config_ = &config;
  buses_ = buses;
  injector_ = injector;
  plan_ = plan;
  if (buses.size() != config.num_buses) {
    *error = "bus count differs from the configuration";
    return false;
  }
  stats_.assign(buses.size(), EmulatorBusStats{});
  trigger_of_bus_.assign(buses.size(), -1);
  by_id_.assign(buses.size(), std::vector<int>(hal::kCanStdIdMask + 1, -1));
  for (std::size_t k = 0; k < config.num_devices; ++k) {
    const drivers::DeviceWiring& d = config.devices[k];
    const drivers::BusConfig& bus = config.buses[d.bus];
    switch (d.kind) {
      case drivers::DeviceKind::kActuator: {
        const int index = static_cast<int>(actuators_.size());
        actuators_.emplace_back(d, bus, config.reply_id, PlantForActuator(d.ranges), dt_s);
        by_id_[d.bus][d.can_id] = index;
        if (trigger_of_bus_[d.bus] < 0) trigger_of_bus_[d.bus] = index;
        if (plan.silence_at > 0 && plan.silence_joint == d.name) silenced_ = index;
        break;
      }
      case drivers::DeviceKind::kImu:
        sensors_.push_back(Sensor{d.bus, true, imus_.size()});
        imus_.emplace_back(d, bus);
        break;
      case drivers::DeviceKind::kFootFt:
        sensors_.push_back(Sensor{d.bus, false, feet_.size()});
        feet_.emplace_back(d, bus, robot_mass_kg);
        break;
    }
  }
  if (trigger_of_bus_.empty() || trigger_of_bus_[0] < 0) {
    *error = "bus 0 has no actuator to count cycles by";
    return false;
  }
  if (plan.silence_at > 0 && silenced_ < 0) {
    *error = "no actuator named " + plan.silence_joint;
    return false;
  }
  const int nb = static_cast<int>(buses.size());
  if (plan.malformed_bus >= nb || plan.bus_off_bus >= nb) {
    *error = "fault on a bus the configuration does not have";
    return false;
  }
  if (plan.bus_off_bus == 0) {
    *error = "bus-off must not hit bus 0: the emulator counts cycles there";
    return false;
  }
  if (plan.bus_off_bus >= 0 && injector == nullptr) {
    *error = "bus-off needs an error injector";
    return false;
  }
  return true;
}

bool Emulator::SetSilenced(const std::string& joint, bool silenced) {
  for (auto& a : actuators_) {
    if (joint == a.wiring().name) {
      a.set_silenced(silenced);
      return true;
    }
  }
  return false;
}

void Emulator::OnCycle() {
  if (silenced_ >= 0 && cycle_ == static_cast<std::int64_t>(plan_.silence_at)) actuators_[silenced_].set_silenced(true);
  if (plan_.bus_off_bus > 0) {
    const hal::BusId b = static_cast<hal::BusId>(plan_.bus_off_bus);
    if (!bus_off_done_ && cycle_ == static_cast<std::int64_t>(plan_.bus_off_at)) {
      bus_off_done_ = true;
      if (injector_->InjectBusOff(b)) ++stats_[b].bus_off_injected;
    }
    if (plan_.restart_after > 0 && !restart_done_ &&
        cycle_ == static_cast<std::int64_t>(plan_.bus_off_at + plan_.restart_after)) {
      restart_done_ = true;
      if (injector_->InjectRestarted(b)) ++stats_[b].restarted_injected;
    }
  }
}

void Emulator::SendBurst(hal::BusId b) {
  // Frames a confused or foreign node could put on the bus. The firmware listens to the reply
  // id and the ids of the sensors on this bus (kernel filters); the rest never reaches it.
  const drivers::BusConfig& bus = config_->buses[b];
  std::vector<hal::CanFrame> passing;
  std::vector<hal::CanFrame> unknown;
  const std::uint16_t reply = config_->reply_id;
  passing.push_back(drivers::FrameForBus(bus, reply, 5));  // reply id, too short
  passing.push_back(drivers::FrameForBus(bus, reply, 8));  // reply id, too long
  hal::CanFrame stranger = drivers::FrameForBus(bus, reply, drivers::kMitReplyLen);
  stranger.data[0] = 200;                                  // a reply from no configured actuator
  passing.push_back(stranger);
  for (const Sensor& s : sensors_) {
    if (s.bus != b) continue;
    const drivers::DeviceWiring& w = s.imu ? imus_[s.index].wiring() : feet_[s.index].wiring();
    passing.push_back(drivers::FrameForBus(bus, w.can_id, 8));  // sensor id, wrong length
    hal::CanFrame invalid = s.imu ? imus_[s.index].Sample(0) : feet_[s.index].Sample(0);
    invalid.data[1] = 0;                                        // status: data not valid
    passing.push_back(invalid);
  }
  unknown.push_back(drivers::FrameForBus(bus, 0x555, 8));
  if (bus.fd) unknown.push_back(drivers::FrameForBus(bus, 0x7EF, 64));
  hal::CanFrame ext = drivers::FrameForBus(bus, 0x1234567, 4);
  ext.flags |= hal::kCanFlagExtended;
  unknown.push_back(ext);
  hal::CanFrame rtr;
  rtr.id = reply;
  rtr.len = 6;
  rtr.flags = hal::kCanFlagRtr;  // a remote request on the reply id
  unknown.push_back(rtr);
  std::vector<hal::CanFrame> all = passing;
  all.insert(all.end(), unknown.begin(), unknown.end());
  const hal::IoResult r = buses_[b]->Send(all);
  stats_[b].tx_frames += r.count;
  if (r.status != Status::kOk || r.count != all.size()) ++stats_[b].send_errors;
  stats_[b].malformed_passing += passing.size();
  stats_[b].malformed_unknown += unknown.size();
}

std::size_t Emulator::Service(std::uint32_t mask) {
  std::size_t received = 0;
  std::array<hal::CanFrame, 64> rx{};
  std::vector<hal::CanFrame> out;
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    if (((mask >> b) & 1u) == 0) continue;
    bool burst = false;
    for (int round = 0; round < 16; ++round) {
      const hal::IoResult r = buses_[b]->Receive(rx);
      received += r.count;
      stats_[b].rx_frames += r.count;
      out.clear();
      for (std::size_t i = 0; i < r.count; ++i) {
        const hal::CanFrame& f = rx[i];
        const int a = f.extended() ? -1 : by_id_[b][f.id];
        if (a < 0) {
          ++stats_[b].foreign_frames;
          continue;
        }
        const bool trigger = a == trigger_of_bus_[b];
        if (trigger && b == 0) {
          ++cycle_;
          OnCycle();
        }
        hal::CanFrame reply;
        if (actuators_[a].Handle(f, &reply)) {
          out.push_back(reply);
          ++stats_[b].replies;
        }
        if (trigger) {
          const std::uint16_t t_us = static_cast<std::uint16_t>((cycle_ * 1000) & 0xFFFF);
          for (const Sensor& s : sensors_) {
            if (s.bus != b) continue;
            out.push_back(s.imu ? imus_[s.index].Sample(t_us) : feet_[s.index].Sample(t_us));
            ++stats_[b].sensor_frames;
          }
          if (static_cast<int>(b) == plan_.malformed_bus && !burst_done_ &&
              cycle_ == static_cast<std::int64_t>(plan_.malformed_at)) {
            burst = true;
            burst_done_ = true;
          }
        }
      }
      if (!out.empty()) {
        const hal::IoResult s = buses_[b]->Send(out);
        stats_[b].tx_frames += s.count;
        if (s.status != Status::kOk || s.count != out.size()) ++stats_[b].send_errors;
      }
      if (r.count < rx.size()) break;
    }
    if (burst) SendBurst(static_cast<hal::BusId>(b));
  }
  return received;
}

}  // namespace fw::vcan_bench
