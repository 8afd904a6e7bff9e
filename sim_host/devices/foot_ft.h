// foot_ft.h: the device side of a foot force/torque sensor: samples a FootWrenchSource at the
// end of every tick, adds white noise, numbers the samples and streams the CAN FD frame, with
// the wire and value faults.
#pragma once

#include <cstdint>

#include "drivers/foot_ft_codec.h"
#include "drivers/wiring.h"
#include "hal/can_frame.h"
#include "hal/time.h"
#include "sim_host/devices/faults.h"
#include "sim_host/devices/plant.h"
#include "sim_host/devices/sensor_model.h"

namespace fw::sim::devices {

struct FootFtConfig {
  drivers::DeviceWiring wiring;  // bus, frame id, foot
  drivers::BusConfig bus;
  SensorNoise noise = SensorNoise{}.Scaled(0.0);  // force_noise_N, torque_noise_Nm; ideal unless set
  std::uint64_t seed = 1;        // noise generator
  std::uint64_t fault_seed = 1;  // wire-fault generator
};

// Measurement: the source's sole-frame wrench plus white noise. Sequence numbers start at 1 and
// advance with every sample, sent or not.
class FootFtDevice {
 public:
  // `source` must outlive the device.
  FootFtDevice(const FootFtConfig& config, FootWrenchSource* source);
  void BeginTick() { source_->BeginTick(); }
  void AfterStep() { source_->AfterStep(); }
  // Samples at sensor time t_ns; false when the faults keep the frame off the wire.
  bool Sample(hal::TimeNs t_ns, hal::CanFrame* out);

  // false (faults unchanged) for a rate outside [0, 1].
  bool SetFaults(const SensorFaults& faults);
  const SensorFaults& faults() const { return faults_; }
  const WireFaultCounters& fault_counters() const { return wire_.counters(); }
  const drivers::DeviceWiring& wiring() const { return config_.wiring; }
  FootWrenchSource* source() const { return source_; }
  // The last sample as encoded (after the value faults).
  const drivers::FootFtSample& last_sample() const { return last_; }

 private:
  FootFtConfig config_;
  FootWrenchSource* source_;
  Rng rng_;
  FaultyWire wire_;
  SensorFaults faults_;
  std::uint8_t sequence_ = 0;
  drivers::FootFtSample last_;
  drivers::FootFtSample stuck_;
  bool stuck_latched_ = false;
};

}  // namespace fw::sim::devices
