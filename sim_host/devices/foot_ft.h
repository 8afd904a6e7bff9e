// foot_ft.h: the device side of a foot force/torque sensor: samples a FootWrenchSource at the
// end of every tick, adds white noise, and streams the CAN FD frame (sensor_device.h:
// numbering, faults, frame).
#pragma once

#include "drivers/foot_ft_codec.h"
#include "sim_host/devices/plant.h"
#include "sim_host/devices/sensor_device.h"

namespace fw::sim::devices {

// Measurement: the source's sole-frame wrench plus white noise (noise.force_noise_N,
// noise.torque_noise_Nm).
class FootFtDevice final : public SensorDevice<drivers::FootFtSample, FootWrenchSource> {
 public:
  FootFtDevice(const SensorConfig& config, FootWrenchSource* source)
      : SensorDevice(config, source), rng_(config.seed) {}
  // Samples at sensor time t_ns; false when the faults keep the frame off the wire.
  bool Sample(hal::TimeNs t_ns, hal::CanFrame* out) {
    const SoleWrench w = source_->Sample();
    const Vec3 f = w.force_N + NoiseVec(rng_, config_.noise.force_noise_N);
    const Vec3 t = w.torque_Nm + NoiseVec(rng_, config_.noise.torque_noise_Nm);
    drivers::FootFtSample s;
    s.force_N = {f.x(), f.y(), f.z()};
    s.torque_Nm = {t.x(), t.y(), t.z()};
    return Send(s, t_ns, out);
  }

 private:
  Rng rng_;
};

}  // namespace fw::sim::devices
