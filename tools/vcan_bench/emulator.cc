// emulator.cc: the device side of the bench buses, with scheduled faults.
#include "tools/vcan_bench/emulator.h"

#include <array>
#include <cmath>

namespace fw::vcan_bench {

bool Emulator::Init(const app::RobotConfig& config, const std::vector<hal::CanBus*>& buses, double dt_s,
                    double robot_mass_kg, const FaultPlan& plan, ErrorInjector* injector, std::string* error) {
  config_ = &config;
  buses_ = buses;
  injector_ = injector;
  plan_ = plan;
  dt_s_ = dt_s;
  cycle_ = -1;
  silenced_ = -1;
  burst_done_ = bus_off_done_ = restart_done_ = false;
  if (buses.size() != config.num_buses) {
    *error = "bus count differs from the configuration";
    return false;
  }
  stats_.assign(buses.size(), EmulatorBusStats{});
  trigger_of_bus_.assign(buses.size(), -1);
  devices_ = sim::devices::DeviceSet(buses.size());
  plants_.clear();
  foot_loads_.clear();
  // A robot of robot_mass_kg standing still: level, at rest, half its weight on each foot.
  sim::devices::SoleWrench half_weight;
  half_weight.force_N = Vec3(0.0, 0.0, 0.5 * robot_mass_kg * 9.81);
  for (std::size_t k = 0; k < config.num_devices; ++k) {
    const drivers::DeviceWiring& d = config.devices[k];
    const drivers::BusConfig& bus = config.buses[d.bus];
    std::string why;
    switch (d.kind) {
      case drivers::DeviceKind::kActuator: {
        const int index = static_cast<int>(devices_.actuators().size());
        plants_.emplace_back(PlantForActuator(d.ranges));
        why = devices_.AddActuator(BenchActuatorConfig(d, bus, config.reply_id), &plants_.back());
        if (trigger_of_bus_[d.bus] < 0) trigger_of_bus_[d.bus] = index;
        if (plan.silence_at > 0 && plan.silence_joint == d.name) silenced_ = index;
        break;
      }
      case drivers::DeviceKind::kImu: {
        sim::devices::SensorConfig c;  // ideal: no noise, no bias
        c.wiring = d;
        c.bus = bus;
        why = devices_.AddImu(c, &still_imu_);
        break;
      }
      case drivers::DeviceKind::kFootFt: {
        sim::devices::SensorConfig c;
        c.wiring = d;
        c.bus = bus;
        foot_loads_.emplace_back(half_weight);
        why = devices_.AddFootFt(c, &foot_loads_.back());
        break;
      }
    }
    if (!why.empty()) {
      *error = why;
      return false;
    }
  }
  hold_error_rad_.assign(devices_.actuators().size(), 0.0);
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
  const int a = devices_.FindActuator(joint.c_str());
  if (a < 0) return false;
  sim::devices::MitActuator& actuator = devices_.actuators()[static_cast<std::size_t>(a)];
  sim::devices::WireFaults faults = actuator.faults();
  faults.silent = silenced;
  return actuator.SetFaults(faults);
}

double Emulator::max_hold_error_rad() const {
  double worst = 0.0;
  for (double e : hold_error_rad_) worst = e > worst ? e : worst;
  return worst;
}

void Emulator::OnCycle() {
  if (silenced_ >= 0 && cycle_ == static_cast<std::int64_t>(plan_.silence_at)) {
    SetSilenced(devices_.actuators()[static_cast<std::size_t>(silenced_)].wiring().name, true);
  }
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
  hal::CanFrame invalid;
  for (sim::devices::ImuDevice& imu : devices_.imus()) {
    if (imu.wiring().bus != b) continue;
    passing.push_back(drivers::FrameForBus(bus, imu.wiring().can_id, 8));  // sensor id, wrong length
    imu.Sample(0, dt_s_, &invalid);
    invalid.data[1] = 0;  // status: data not valid
    passing.push_back(invalid);
  }
  for (sim::devices::FootFtDevice& ft : devices_.feet()) {
    if (ft.wiring().bus != b) continue;
    passing.push_back(drivers::FrameForBus(bus, ft.wiring().can_id, 8));
    ft.Sample(0, &invalid);
    invalid.data[1] = 0;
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
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    if (((mask >> b) & 1u) == 0) continue;
    bool burst = false;
    for (int round = 0; round < 16; ++round) {
      const hal::IoResult r = buses_[b]->Receive(rx);
      received += r.count;
      stats_[b].rx_frames += r.count;
      out_.Clear();
      for (std::size_t i = 0; i < r.count; ++i) {
        const hal::CanFrame& f = rx[i];
        sim::devices::MitActuator* actuator =
            f.extended() ? nullptr : devices_.ActuatorAt(static_cast<hal::BusId>(b), f.id);
        if (actuator == nullptr) {
          ++stats_[b].foreign_frames;
          continue;
        }
        const std::size_t a = static_cast<std::size_t>(actuator - devices_.actuators().data());
        const bool trigger = static_cast<int>(a) == trigger_of_bus_[b];
        if (trigger && b == 0) {
          ++cycle_;
          OnCycle();
        }
        const std::size_t before = out_.size();
        if (AnswerFrame(f, dt_s_, actuator, &plants_[a], &out_) == sim::devices::FrameUse::kAccepted &&
            actuator->motor_on() && actuator->last_kind() == drivers::MitFrameKind::kCommand &&
            actuator->last_command().kp_Nm_per_rad > 0.0) {
          hold_error_rad_[a] = std::fabs(actuator->q_rad() - actuator->last_command().q_rad);
        }
        stats_[b].replies += out_.size() - before;
        if (trigger) {
          // The sensors on this bus sample once per cycle, on the sensor clock of the cycle.
          const hal::TimeNs t_ns = cycle_ * hal::kNsPerMs;
          hal::CanFrame frame;
          for (sim::devices::ImuDevice& imu : devices_.imus()) {
            if (imu.wiring().bus == b && imu.Sample(t_ns, dt_s_, &frame) && out_.Push(frame)) ++stats_[b].sensor_frames;
          }
          for (sim::devices::FootFtDevice& ft : devices_.feet()) {
            if (ft.wiring().bus == b && ft.Sample(t_ns, &frame) && out_.Push(frame)) ++stats_[b].sensor_frames;
          }
          if (static_cast<int>(b) == plan_.malformed_bus && !burst_done_ &&
              cycle_ == static_cast<std::int64_t>(plan_.malformed_at)) {
            burst = true;
            burst_done_ = true;
          }
        }
      }
      if (out_.size() > 0) {
        const hal::IoResult s = buses_[b]->Send(out_.frames());
        stats_[b].tx_frames += s.count;
        if (s.status != Status::kOk || s.count != out_.size()) ++stats_[b].send_errors;
      }
      if (r.count < rx.size()) break;
    }
    if (burst) SendBurst(static_cast<hal::BusId>(b));
  }
  return received;
}

}  // namespace fw::vcan_bench
