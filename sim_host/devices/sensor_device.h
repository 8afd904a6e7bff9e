// sensor_device.h: what the simulated IMU and F/T sensors share around their measurement
// models: the source's per-tick calls, sequence numbers, sample time, the value and wire faults,
// and the frame.
#pragma once

#include <cstdint>
#include <cstring>
#include <limits>

#include "drivers/foot_ft_codec.h"
#include "drivers/imu_codec.h"
#include "drivers/wiring.h"
#include "hal/can_frame.h"
#include "hal/time.h"
#include "sim_host/devices/faults.h"
#include "sim_host/devices/sensor_model.h"

namespace fw::sim::devices {

struct SensorConfig {
  drivers::DeviceWiring wiring;  // bus, frame id (and foot of an F/T sensor)
  drivers::BusConfig bus;
  SensorNoise noise = SensorNoise{}.Scaled(0.0);  // ideal unless set
  std::uint64_t seed = 1;                         // noise and bias generator
  std::uint64_t fault_seed = 1;                   // wire-fault generator
};

// The measured fields of each sample, and whether the clamp fault rails them (the IMU's
// orientation has no clamped bit in its frame).
template <class Visit>
void ForEachValue(drivers::ImuSample& s, Visit&& visit) {
  visit(s.quat_wxyz, false);
  visit(s.gyro_radps, true);
  visit(s.accel_mps2, true);
}
template <class Visit>
void ForEachValue(drivers::FootFtSample& s, Visit&& visit) {
  visit(s.force_N, true);
  visit(s.torque_Nm, true);
}

// The frame of a sample. Non-finite values (the NaN fault) go out as the codec defines them:
// zeros with the valid bit clear.
inline void PutPayload(const drivers::ImuSample& s, hal::CanFrame* f) {
  std::array<std::uint8_t, drivers::kImuFrameLen> payload{};
  IgnoreStatus(drivers::EncodeImuFrame(s, &payload), "non-finite values go out as the codec defines");
  std::memcpy(f->data.data(), payload.data(), payload.size());
}
inline void PutPayload(const drivers::FootFtSample& s, hal::CanFrame* f) {
  std::array<std::uint8_t, drivers::kFootFtFrameLen> payload{};
  IgnoreStatus(drivers::EncodeFootFtFrame(s, &payload), "non-finite values go out as the codec defines");
  std::memcpy(f->data.data(), payload.data(), payload.size());
}
inline std::uint8_t FrameLength(const drivers::ImuSample&) { return drivers::kImuFrameLen; }
inline std::uint8_t FrameLength(const drivers::FootFtSample&) { return drivers::kFootFtFrameLen; }

// Sequence numbers start at 1 and advance with every sample, sent or not.
template <class Sample, class Source>
class SensorDevice {
 public:
  void BeginTick() { source_->BeginTick(); }
  void AfterStep() { source_->AfterStep(); }
  // false (faults unchanged) for a rate outside [0, 1].
  bool SetFaults(const SensorFaults& faults) {
    if (!wire_.Set(faults.wire)) return false;
    faults_ = faults;
    if (faults.value != SensorValueFault::kStuck) stuck_latched_ = false;
    return true;
  }
  const SensorFaults& faults() const { return faults_; }
  const WireFaultCounters& fault_counters() const { return wire_.counters(); }
  const drivers::DeviceWiring& wiring() const { return config_.wiring; }
  Source* source() const { return source_; }
  // The last sample as encoded (after the value faults).
  const Sample& last_sample() const { return last_; }

 protected:
  // `source` must outlive the device.
  SensorDevice(const SensorConfig& config, Source* source)
      : config_(config), source_(source), wire_(config.fault_seed) {}

  // Numbers the measured sample, stamps it with sensor time t_ns, applies the value fault and
  // frames it; false when the wire faults keep it off the wire.
  bool Send(Sample s, hal::TimeNs t_ns, hal::CanFrame* out) {
    s.sequence = ++sequence_;
    s.sample_time_us = SensorClockUs16(t_ns);
    switch (faults_.value) {
      case SensorValueFault::kNone:
        break;
      case SensorValueFault::kNaN:
        ForEachValue(
            s, [](auto& field, bool) { field.fill(std::numeric_limits<double>::quiet_NaN()); });
        break;
      case SensorValueFault::kStuck: {
        if (!stuck_latched_) {
          stuck_ = last_;
          stuck_latched_ = true;
        }
        const std::uint8_t sequence = s.sequence;
        const std::uint16_t time_us = s.sample_time_us;
        s = stuck_;
        s.sequence = sequence;
        s.sample_time_us = time_us;
        break;
      }
      case SensorValueFault::kClamp:
        ForEachValue(s, [](auto& field, bool railable) {
          if (railable) {
            for (double& v : field) v = Railed(v);
          }
        });
        break;
    }
    last_ = s;
    *out = drivers::FrameForBus(config_.bus, config_.wiring.can_id, FrameLength(s));
    PutPayload(s, out);
    return wire_.Transmit(out);
  }

  SensorConfig config_;
  Source* source_;

 private:
  FaultyWire wire_;
  SensorFaults faults_;
  std::uint8_t sequence_ = 0;
  Sample last_;
  Sample stuck_;
  bool stuck_latched_ = false;
};

}  // namespace fw::sim::devices
