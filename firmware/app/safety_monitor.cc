// safety_monitor.cc: stale / bus-off / non-finite trips and the damping command.
#include "firmware/app/safety_monitor.h"

#include <cmath>

namespace fw::app {
namespace {

template <std::size_t N>
bool AllFinite(const std::array<double, N>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

}  // namespace

const char* TripReasonName(TripReason reason) {
  switch (reason) {
    case TripReason::kNone: return "none";
    case TripReason::kStaleActuator: return "stale_actuator";
    case TripReason::kBusOff: return "bus_off";
    case TripReason::kNonFiniteSensor: return "non_finite_sensor";
    case TripReason::kControllerStop: return "controller_stop";
  }
  return "unknown";
}

Status SafetyMonitor::Configure(const SafetyConfig& config) {
  configured_ = false;
  if (config.num_joints > hal::kMaxJoints || config.stale_limit_cycles == 0) return Status::kInvalidInput;
  for (std::size_t i = 0; i < config.num_joints; ++i) {
    const double kd = config.damping_kd_Nms_per_rad[i];
    if (!std::isfinite(kd) || kd <= 0.0) return Status::kInvalidInput;
  }
  config_ = config;
  configured_ = true;
  Reset();
  return Status::kOk;
}

void SafetyMonitor::Reset() {
  trip_ = TripInfo{};
  stale_events_ = 0;
  over_ = {};
  first_over_cycle_ = {};
}

void SafetyMonitor::Trip(TripReason reason, int index, std::uint64_t cycle) {
  if (tripped()) return;
  trip_.reason = reason;
  trip_.index = index;
  trip_.cycle = cycle;
}

bool SafetyMonitor::Check(const hal::SensorFrame& sensors, std::span<const hal::BusState> bus_states,
                          std::uint64_t cycle, bool armed) {
  if (!configured_) return tripped();
  const std::size_t n = sensors.num_joints < config_.num_joints ? sensors.num_joints : config_.num_joints;
  for (std::size_t i = 0; i < n; ++i) {
    const hal::JointMeasurement& j = sensors.joints[i];
    if (!std::isfinite(j.q_rad) || !std::isfinite(j.qd_radps) || !std::isfinite(j.tau_Nm)) {
      Trip(TripReason::kNonFiniteSensor, static_cast<int>(i), cycle);
    }
    const bool over = j.freshness.missed_cycles > config_.stale_limit_cycles;
    if (over && !over_[i] && armed) {
      ++stale_events_;
      if (first_over_cycle_[i] == 0) first_over_cycle_[i] = cycle;
      Trip(TripReason::kStaleActuator, static_cast<int>(i), cycle);
    }
    over_[i] = over && armed;
  }
  if (!AllFinite(sensors.imu.quat_wxyz) || !AllFinite(sensors.imu.gyro_radps) || !AllFinite(sensors.imu.accel_mps2)) {
    Trip(TripReason::kNonFiniteSensor, -1, cycle);
  }
  for (std::size_t f = 0; f < hal::kNumFeet; ++f) {
    if (!AllFinite(sensors.foot_wrench[f].force_N) || !AllFinite(sensors.foot_wrench[f].torque_Nm)) {
      Trip(TripReason::kNonFiniteSensor, -2 - static_cast<int>(f), cycle);
    }
  }
  for (std::size_t b = 0; b < bus_states.size(); ++b) {
    if (bus_states[b] == hal::BusState::kBusOff) Trip(TripReason::kBusOff, static_cast<int>(b), cycle);
  }
  return tripped();
}

void SafetyMonitor::ApplyDamping(hal::CommandFrame* cmd) const {
  cmd->motors_enabled = true;
  cmd->num_joints = config_.num_joints;
  for (std::size_t i = 0; i < config_.num_joints; ++i) {
    hal::JointCommand& c = cmd->joints[i];
    c.q_rad = 0.0;
    c.qd_radps = 0.0;
    c.kp_Nm_per_rad = 0.0;
    c.kd_Nms_per_rad = config_.damping_kd_Nms_per_rad[i];
    c.tau_ff_Nm = 0.0;
  }
}

}  // namespace fw::app
