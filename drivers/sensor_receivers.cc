// sensor_receivers.cc: IMU and foot F/T frame reception and freshness.
#include "drivers/sensor_receivers.h"

namespace fw::drivers {

Status SensorReceivers::Init(const Wiring& wiring) {
  if (ValidateWiring(wiring) != Status::kOk) return Status::kInvalidInput;
  imu_ = Slot{};
  feet_ = {};
  imu_data_ = hal::ImuMeasurement{};
  foot_data_ = {};
  counters_ = SensorCounters{};
  for (const DeviceWiring& d : wiring.devices) {
    Slot* slot = nullptr;
    if (d.kind == DeviceKind::kImu && !imu_.present) slot = &imu_;
    if (d.kind == DeviceKind::kFootFt && !feet_[d.foot].present) slot = &feet_[d.foot];
    if (slot == nullptr) continue;
    slot->present = true;
    slot->bus = d.bus;
    slot->can_id = d.can_id;
  }
  return Status::kOk;
}

bool SensorReceivers::Accept(Slot& slot, std::uint8_t sequence) {
  if (slot.seen_any && sequence == slot.last_sequence) {
    ++counters_.duplicates;
    return false;
  }
  slot.seen_any = true;
  slot.last_sequence = sequence;
  slot.got = true;
  ++counters_.frames;
  return true;
}

bool SensorReceivers::Consume(hal::BusId bus, const hal::CanFrame& f) {
  if (f.extended()) return false;
  if (imu_.present && bus == imu_.bus && f.id == imu_.can_id) {
    ImuSample s;
    std::uint8_t status = 0;
    if (DecodeImuFrame(f.data.data(), f.len, &s, &status) != Status::kOk) {
      ++counters_.parse_errors;
    } else if ((status & kImuStatusOrientationValid) == 0) {
      ++counters_.invalid;
    } else if (Accept(imu_, s.sequence)) {
      imu_data_.quat_wxyz = s.quat_wxyz;
      imu_data_.gyro_radps = s.gyro_radps;
      imu_data_.accel_mps2 = s.accel_mps2;
    }
    return true;
  }
  for (std::size_t foot = 0; foot < hal::kNumFeet; ++foot) {
    Slot& slot = feet_[foot];
    if (!slot.present || bus != slot.bus || f.id != slot.can_id) continue;
    FootFtSample s;
    std::uint8_t status = 0;
    if (DecodeFootFtFrame(f.data.data(), f.len, &s, &status) != Status::kOk) {
      ++counters_.parse_errors;
    } else if ((status & kFootFtStatusValid) == 0) {
      ++counters_.invalid;
    } else if (Accept(slot, s.sequence)) {
      foot_data_[foot].force_N = s.force_N;
      foot_data_[foot].torque_Nm = s.torque_Nm;
    }
    return true;
  }
  return false;
}

void SensorReceivers::Close(Slot& slot) {
  if (slot.got) {
    slot.freshness.valid = true;
    slot.freshness.stale = false;
    slot.freshness.missed_cycles = 0;
  } else {
    slot.freshness.stale = true;
    if (slot.freshness.missed_cycles < 0xFFFF) ++slot.freshness.missed_cycles;
  }
  slot.got = false;
}

void SensorReceivers::EndCycle() {
  Close(imu_);
  imu_data_.freshness = imu_.freshness;
  for (std::size_t foot = 0; foot < hal::kNumFeet; ++foot) {
    Close(feet_[foot]);
    foot_data_[foot].freshness = feet_[foot].freshness;
  }
}

void SensorReceivers::Fill(hal::SensorFrame* out) const {
  out->imu = imu_data_;
  out->foot_wrench = foot_data_;
}

}  // namespace fw::drivers
