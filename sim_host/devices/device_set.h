// device_set.h: the simulated devices of a robot's buses in one place: frames routed to the
// actuator they address, the per-tick calls in a fixed order, and each bus's outgoing frames.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hal/can_bus.h"
#include "sim_host/devices/foot_ft.h"
#include "sim_host/devices/frame_outbox.h"
#include "sim_host/devices/imu.h"
#include "sim_host/devices/mit_actuator.h"

namespace fw::sim::devices {

// Set-up (Add*) allocates; the per-tick calls do not. Per tick:
//   ReceiveFrom(buses) (or Deliver per frame), BeginTick(), per physics step BeforeStep(h) /
//   the plant steps / AfterStep(), then SendTo(t, dt, buses) (or Emit and the outboxes).
class DeviceSet {
 public:
  // Frames drained per bus and call of ReceiveFrom: kReceiveBatches batches of kReceiveBatch.
  static constexpr std::size_t kReceiveBatch = 64;
  static constexpr int kReceiveBatches = 64;

  explicit DeviceSet(std::size_t num_buses = 0);

  // "" when added, else why not (bad configuration, a bus out of range, an id taken on the bus).
  // Plants and sources must outlive the set.
  std::string AddActuator(const MitActuatorConfig& config, JointPlant* plant);
  std::string AddImu(const SensorConfig& config, ImuSource* source) {
    return AddSensor("IMU ", config, source, &imus_);
  }
  std::string AddFootFt(const SensorConfig& config, FootWrenchSource* source) {
    return AddSensor("F/T sensor ", config, source, &feet_);
  }

  // The frame goes to the actuator it addresses on `bus`; false (counted in foreign_frames)
  // when there is none.
  bool Deliver(hal::BusId bus, const hal::CanFrame& frame);
  // Receives what is pending on buses[b] (the device side of bus b) and delivers it.
  void ReceiveFrom(std::span<hal::CanBus* const> buses);
  void BeginTick();
  void BeforeStep(double h_s);
  void AfterStep();
  // Fills the outboxes with this tick's frames, per bus: the actuators' replies in the order
  // they were added, then the IMU frames, then the F/T frames, sampled at sensor time t_ns.
  void Emit(hal::TimeNs t_ns, double tick_dt_s);
  // Emit, then buses[b]->Send(outbox(b)) for every bus.
  void SendTo(hal::TimeNs t_ns, double tick_dt_s, std::span<hal::CanBus* const> buses);

  const FrameOutbox& outbox(hal::BusId bus) const { return outboxes_[bus]; }
  std::size_t num_buses() const { return outboxes_.size(); }
  std::vector<MitActuator>& actuators() { return actuators_; }
  const std::vector<MitActuator>& actuators() const { return actuators_; }
  std::vector<ImuDevice>& imus() { return imus_; }
  const std::vector<ImuDevice>& imus() const { return imus_; }
  std::vector<FootFtDevice>& feet() { return feet_; }
  const std::vector<FootFtDevice>& feet() const { return feet_; }
  // Index into actuators() of the actuator of this joint, or -1.
  int FindActuator(const char* joint) const;
  // The actuator with this CAN id on this bus, or null.
  MitActuator* ActuatorAt(hal::BusId bus, std::uint32_t can_id);
  std::uint64_t foreign_frames() const { return foreign_frames_; }

 private:
  std::string CheckFrameId(hal::BusId bus, std::uint16_t can_id) const;
  template <class Device, class Source>
  std::string AddSensor(const char* what, const SensorConfig& config, Source* source,
                        std::vector<Device>* devices) {
    std::string why = CheckFrameId(config.wiring.bus, config.wiring.can_id);
    if (why.empty() && source == nullptr) why = "no source";
    if (!why.empty()) return what + std::string(config.wiring.name) + ": " + why;
    id_taken_[config.wiring.bus][config.wiring.can_id] = true;
    devices->emplace_back(config, source);
    return "";
  }

  std::vector<MitActuator> actuators_;
  std::vector<ImuDevice> imus_;
  std::vector<FootFtDevice> feet_;
  std::vector<std::vector<int>> actuator_by_id_;  // [bus][11-bit id] -> index or -1
  std::vector<std::vector<bool>> id_taken_;       // [bus][11-bit id], actuators and sensors
  std::vector<FrameOutbox> outboxes_;
  std::vector<hal::CanFrame> rx_;
  std::uint64_t foreign_frames_ = 0;
};

}  // namespace fw::sim::devices
