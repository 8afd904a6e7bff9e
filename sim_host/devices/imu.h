// imu.h: the device side of the pelvis IMU: samples an ImuSource at the end of every tick,
// adds its low-pass, bias and white noise, numbers the samples and streams the CAN FD frame,
// with the wire and value faults.
#pragma once

#include <cstdint>

#include "drivers/imu_codec.h"
#include "drivers/wiring.h"
#include "hal/can_frame.h"
#include "hal/time.h"
#include "sim_host/devices/faults.h"
#include "sim_host/devices/plant.h"
#include "sim_host/devices/sensor_model.h"

namespace fw::sim::devices {

struct ImuConfig {
  drivers::DeviceWiring wiring;  // bus and frame id
  drivers::BusConfig bus;
  SensorNoise noise = SensorNoise{}.Scaled(0.0);  // ideal unless set
  std::uint64_t seed = 1;        // noise and bias generator
  std::uint64_t fault_seed = 1;  // wire-fault generator
};

// Measurement: the source's orientation turned by a small random tilt (white, noise.
// orientation_noise_rad per axis) and renormalised to the w >= 0 hemisphere; rate and specific
// force through a first-order low-pass of noise.imu_bandwidth_Hz (started at the first sample),
// plus a constant bias drawn at construction and white noise. Sequence numbers start at 1 and
// advance with every sample, sent or not.
class ImuDevice {
 public:
  // `source` must outlive the device.
  ImuDevice(const ImuConfig& config, ImuSource* source);
  void BeginTick() { source_->BeginTick(); }
  void AfterStep() { source_->AfterStep(); }
  // Samples at sensor time t_ns; false when the faults keep the frame off the wire.
  bool Sample(hal::TimeNs t_ns, double tick_dt_s, hal::CanFrame* out);

  // false (faults unchanged) for a rate outside [0, 1].
  bool SetFaults(const SensorFaults& faults);
  const SensorFaults& faults() const { return faults_; }
  const WireFaultCounters& fault_counters() const { return wire_.counters(); }
  const drivers::DeviceWiring& wiring() const { return config_.wiring; }
  // The last sample as encoded (after the value faults).
  const drivers::ImuSample& last_sample() const { return last_; }

 private:
  ImuConfig config_;
  ImuSource* source_;
  Rng rng_;
  FaultyWire wire_;
  SensorFaults faults_;
  Vec3 gyro_bias_, accel_bias_;
  Vec3 gyro_filtered_ = Vec3::Zero(), accel_filtered_ = Vec3::Zero();
  bool filter_started_ = false;
  std::uint8_t sequence_ = 0;
  drivers::ImuSample last_;
  drivers::ImuSample stuck_;
  bool stuck_latched_ = false;
};

}  // namespace fw::sim::devices
