// test_devices.h: the driver tests' devices: the simulated-device library (sim_host/devices/)
// on every device of a wiring, over plants that do not move: actuators on locked joints at
// q = 0.01 * id (so a reply shows which actuator sent it), explicit law, ideal encoder; an IMU
// at rest reading +9.8 m/s^2; F/T sensors carrying 100 N (left) and 200 N (right) along z.
#pragma once

#include <deque>
#include <string>

#include "drivers/wiring.h"
#include "hal/sim/sim_can_network.h"
#include "sim_host/devices/device_set.h"
#include "sim_host/devices/still_plants.h"

namespace fw::drivers::testing {

class FakeDevices {
 public:
  static constexpr double kTickDt_s = 1e-3;

  FakeDevices(const Wiring& wiring, hal::sim::SimCanNetwork* net)
      : devices_(wiring.buses.size()), imu_(9.8) {
    for (std::size_t b = 0; b < wiring.buses.size(); ++b) {
      ports_[b] = net->Port(static_cast<hal::BusId>(b), hal::sim::Side::kDevices);
    }
    for (const DeviceWiring& d : wiring.devices) {
      std::string why;
      if (d.kind == DeviceKind::kActuator) {
        sim::devices::MitActuatorConfig c;
        c.wiring = d;
        c.bus = wiring.buses[d.bus];
        c.reply_id = wiring.reply_id;
        c.effort_limit_Nm = d.ranges.tau_max_Nm;
        c.implicit_law = false;
        c.encoder_bits = 0;
        joints_.emplace_back(0.01 * d.can_id);
        why = devices_.AddActuator(c, &joints_.back());
      } else if (d.kind == DeviceKind::kImu) {
        sim::devices::SensorConfig c;
        c.wiring = d;
        c.bus = wiring.buses[d.bus];
        why = devices_.AddImu(c, &imu_);
      } else {
        sim::devices::SensorConfig c;
        c.wiring = d;
        c.bus = wiring.buses[d.bus];
        sim::devices::SoleWrench w;
        w.force_N = Vec3(0.0, 0.0, 100.0 * (d.foot + 1));
        loads_.emplace_back(w);
        why = devices_.AddFootFt(c, &loads_.back());
      }
      if (!why.empty()) ok_ = false;
    }
  }
  bool ok() const { return ok_; }

  // One bus cycle of the devices: take the commands, one step, replies and sensor frames.
  void Cycle() {
    const std::span<hal::CanBus* const> buses(ports_.data(), devices_.num_buses());
    devices_.ReceiveFrom(buses);
    devices_.BeginTick();
    devices_.BeforeStep(kTickDt_s);
    devices_.AfterStep();
    devices_.SendTo(t_ns_, kTickDt_s, buses);
    t_ns_ += hal::kNsPerMs;
  }

  // The actuator with this CAN id on this bus (it must exist).
  sim::devices::MitActuator& actuator(hal::BusId bus, std::uint16_t id) {
    return *devices_.ActuatorAt(bus, id);
  }
  void SetSilent(hal::BusId bus, std::uint16_t id, bool silent) {
    sim::devices::WireFaults f;
    f.silent = silent;
    actuator(bus, id).SetFaults(f);
  }
  // Sensors stop (or resume) sending; they keep sampling.
  void SetSensorsStreaming(bool streaming) {
    sim::devices::SensorFaults f;
    f.wire.silent = !streaming;
    for (auto& imu : devices_.imus()) imu.SetFaults(f);
    for (auto& ft : devices_.feet()) ft.SetFaults(f);
  }
  sim::devices::DeviceSet& devices() { return devices_; }

 private:
  sim::devices::DeviceSet devices_;
  std::array<hal::CanBus*, hal::kMaxBuses> ports_{};
  std::deque<sim::devices::LockedJoint> joints_;
  sim::devices::StillImu imu_;
  std::deque<sim::devices::ConstantWrench> loads_;
  hal::TimeNs t_ns_ = 0;
  bool ok_ = true;
};

}  // namespace fw::drivers::testing
