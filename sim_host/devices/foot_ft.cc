// foot_ft.cc: the simulated foot force/torque sensor (measurement model, frame, faults).
#include "sim_host/devices/foot_ft.h"

#include <cstring>
#include <limits>

namespace fw::sim::devices {

FootFtDevice::FootFtDevice(const FootFtConfig& config, FootWrenchSource* source)
    : config_(config), source_(source), rng_(config.seed), wire_(config.fault_seed) {}

bool FootFtDevice::SetFaults(const SensorFaults& faults) {
  if (!wire_.Set(faults.wire)) return false;
  faults_ = faults;
  if (faults.value != SensorValueFault::kStuck) stuck_latched_ = false;
  return true;
}

bool FootFtDevice::Sample(hal::TimeNs t_ns, hal::CanFrame* out) {
  const SoleWrench w = source_->Sample();
  const Vec3 f = w.force_N + NoiseVec(rng_, config_.noise.force_noise_N);
  const Vec3 t = w.torque_Nm + NoiseVec(rng_, config_.noise.torque_noise_Nm);
  drivers::FootFtSample s;
  s.sequence = ++sequence_;
  s.sample_time_us = SensorClockUs16(t_ns);
  s.force_N = {f.x(), f.y(), f.z()};
  s.torque_Nm = {t.x(), t.y(), t.z()};

  switch (faults_.value) {
    case SensorValueFault::kNone: break;
    case SensorValueFault::kNaN: {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      s.force_N = {nan, nan, nan};
      s.torque_Nm = {nan, nan, nan};
      break;
    }
    case SensorValueFault::kStuck:
      if (!stuck_latched_) {
        stuck_ = last_;
        stuck_latched_ = true;
      }
      s.force_N = stuck_.force_N;
      s.torque_Nm = stuck_.torque_Nm;
      break;
    case SensorValueFault::kClamp:
      for (double& v : s.force_N) v = Railed(v);
      for (double& v : s.torque_Nm) v = Railed(v);
      break;
  }
  last_ = s;

  std::array<std::uint8_t, drivers::kFootFtFrameLen> payload{};
  // Non-finite values (the NaN fault) go out as the codec defines them: zeros, valid bit clear.
  (void)drivers::EncodeFootFtFrame(s, &payload);
  *out = drivers::FrameForBus(config_.bus, config_.wiring.can_id, drivers::kFootFtFrameLen);
  std::memcpy(out->data.data(), payload.data(), payload.size());
  return wire_.Transmit(out);
}

}  // namespace fw::sim::devices
