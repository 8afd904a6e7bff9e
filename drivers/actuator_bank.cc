// actuator_bank.cc: the multi-bus MIT actuator bank.
#include "drivers/actuator_bank.h"

#include <cstring>

#include "drivers/mit_protocol.h"

namespace fw::drivers {

Status ActuatorBank::Init(const Wiring& wiring, std::span<hal::CanBus* const> buses,
                                  std::span<const char* const> joint_names) {
  ready_ = false;
  if (ValidateWiring(wiring) != Status::kOk || buses.size() != wiring.buses.size()) {
    return Status::kInvalidInput;
  }
  if (joint_names.size() > kMaxActuators) return Status::kCapacityExceeded;
  for (std::size_t b = 0; b < hal::kMaxBuses; ++b) {
    index_[b].fill(-1);
    buses_[b] = b < buses.size() ? buses[b] : nullptr;
    if (b < buses.size() && buses[b] == nullptr) return Status::kInvalidInput;
  }
  for (std::size_t i = 0; i < joint_names.size(); ++i) {
    const int d = FindDevice(wiring, joint_names[i], DeviceKind::kActuator);
    if (d < 0) return Status::kNotFound;
    const DeviceWiring& dw = wiring.devices[static_cast<std::size_t>(d)];
    actuators_[i] = Actuator{};
    actuators_[i].wiring = &dw;
    index_[dw.bus][dw.can_id] = static_cast<std::int8_t>(i);
  }
  num_ = joint_names.size();
  num_buses_ = buses.size();
  reply_id_ = wiring.reply_id;
  bus_configs_ = wiring.buses;
  counters_ = BankCounters{};
  ready_ = true;
  return Status::kOk;
}

bool ActuatorBank::HandleReply(hal::BusId bus, const hal::CanFrame& f) {
  if (f.id != reply_id_ || f.extended() || f.len != kMitReplyLen) return false;
  const std::int8_t i = index_[bus][f.data[0]];
  if (i < 0) return false;
  Actuator& a = actuators_[static_cast<std::size_t>(i)];
  MitReply reply;
  if (DecodeMitReply(f.data.data(), f.len, a.wiring->ranges, &reply) != Status::kOk) {
    ++counters_.parse_errors;
    return true;
  }
  if (a.replied) ++counters_.duplicate_replies;
  a.replied = true;
  a.m.q_rad = reply.q_rad;
  a.m.qd_radps = reply.qd_radps;
  a.m.tau_Nm = reply.tau_Nm;
  ++counters_.replies;
  return true;
}

Status ActuatorBank::ReceiveReplies(FrameSink* sink) {
  if (!ready_) return Status::kNotReady;
  Status result = Status::kOk;
  for (std::size_t b = 0; b < num_buses_; ++b) {
    const hal::BusId bus = static_cast<hal::BusId>(b);
    bool drained = false;
    for (std::size_t batch = 0; batch < kMaxRxBatchesPerBus && !drained; ++batch) {
      const hal::IoResult r = buses_[b]->Receive(rx_);
      if (r.status != Status::kOk) {
        ++counters_.bus_errors;
        result = r.status;
      }
      for (std::size_t k = 0; k < r.count; ++k) {
        if (HandleReply(bus, rx_[k])) continue;
        if (sink == nullptr || !sink->Consume(bus, rx_[k])) ++counters_.unknown_frames;
      }
      drained = r.count < rx_.size();
    }
    if (!drained) result = Status::kCapacityExceeded;
  }
  for (std::size_t i = 0; i < num_; ++i) {
    Actuator& a = actuators_[i];
    if (a.replied) {
      a.m.freshness.valid = true;
      a.m.freshness.stale = false;
      a.m.freshness.missed_cycles = 0;
      if (a.state == MotorState::kEntering) a.state = MotorState::kOn;
    } else {
      a.m.freshness.stale = true;
      if (a.m.freshness.missed_cycles < 0xFFFF) ++a.m.freshness.missed_cycles;
    }
    a.replied = false;
  }
  return result;
}

Status ActuatorBank::SendCommands(const hal::CommandFrame& commands) {
  if (!ready_) return Status::kNotReady;
  Status result = Status::kOk;
  const bool count_ok = commands.num_joints == num_;
  if (!count_ok) result = Status::kInvalidInput;
  const bool enabled = commands.motors_enabled && count_ok;
  for (std::size_t b = 0; b < num_buses_; ++b) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < num_; ++i) {
      Actuator& a = actuators_[i];
      if (a.wiring->bus != b) continue;
      MitPayload payload;
      if (!enabled) {
        a.state = MotorState::kOff;
        payload = EncodeMitSpecial(MitFrameKind::kExitMotorMode, a.wiring->ranges);
      } else {
        if (a.state == MotorState::kOn && a.m.freshness.missed_cycles >= kReenterAfterCycles) {
          a.state = MotorState::kEntering;
          ++counters_.reenters;
        }
        if (a.state == MotorState::kOff) a.state = MotorState::kEntering;
        if (a.state == MotorState::kEntering) {
          payload = EncodeMitSpecial(MitFrameKind::kEnterMotorMode, a.wiring->ranges);
        } else if (EncodeMitCommand(commands.joints[i], a.wiring->ranges, &payload) != Status::kOk) {
          result = Status::kInvalidInput;
        }
      }
      tx_[n] = FrameForBus(bus_configs_[b], a.wiring->can_id, kMitCommandLen);
      std::memcpy(tx_[n].data.data(), payload.data(), payload.size());
      ++n;
    }
    if (n == 0) continue;
    const hal::IoResult r = buses_[b]->Send(std::span<const hal::CanFrame>(tx_.data(), n));
    if (r.status != Status::kOk) {
      ++counters_.bus_errors;
      result = r.status;
    }
  }
  return result;
}

void ActuatorBank::Fill(hal::SensorFrame* out) const {
  out->num_joints = static_cast<std::uint16_t>(num_);
  for (std::size_t i = 0; i < num_; ++i) out->joints[i] = actuators_[i].m;
}

std::size_t ActuatorBank::num_stale() const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < num_; ++i) n += actuators_[i].m.freshness.stale ? 1 : 0;
  return n;
}

}  // namespace fw::drivers
