// hold_posture.cc: the hold-posture (freeze) behaviour.
#include "firmware/behaviour/hold_posture.h"

#include <cmath>

namespace fw::behaviour {
namespace {
double Clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }
}  // namespace

Status HoldPosture::Configure(const HoldPostureConfig& c) {
  phase_ = Phase::kUnconfigured;
  configured_ = false;
  if (c.num_joints > hal::kMaxJoints || !std::isfinite(c.ramp_s) || c.ramp_s < 0.0) return Status::kInvalidInput;
  for (std::size_t i = 0; i < c.num_joints; ++i) {
    const bool finite = std::isfinite(c.q_nominal_rad[i]) && std::isfinite(c.kp_Nm_per_rad[i]) &&
                        std::isfinite(c.kd_Nms_per_rad[i]) && !std::isnan(c.q_lower_rad[i]) &&
                        !std::isnan(c.q_upper_rad[i]);
    if (!finite || c.q_lower_rad[i] > c.q_upper_rad[i] || c.kp_Nm_per_rad[i] < 0.0 || c.kd_Nms_per_rad[i] < 0.0 ||
        c.q_nominal_rad[i] < c.q_lower_rad[i] || c.q_nominal_rad[i] > c.q_upper_rad[i]) {
      return Status::kInvalidInput;
    }
  }
  config_ = c;
  configured_ = true;
  Reset();
  return Status::kOk;
}

void HoldPosture::Reset() {
  if (!configured_) return;
  phase_ = Phase::kWaiting;
  last_ = hal::CommandFrame{};
  CommandDamping(&last_);
}

void HoldPosture::CommandHold(hal::CommandFrame* out) const {
  out->motors_enabled = true;
  out->num_joints = config_.num_joints;
  for (std::size_t i = 0; i < config_.num_joints; ++i) {
    out->joints[i] = hal::JointCommand{config_.q_nominal_rad[i], 0.0, config_.kp_Nm_per_rad[i],
                                       config_.kd_Nms_per_rad[i], 0.0};
  }
}

void HoldPosture::CommandDamping(hal::CommandFrame* out) const {
  out->motors_enabled = true;
  out->num_joints = config_.num_joints;
  for (std::size_t i = 0; i < config_.num_joints; ++i) {
    out->joints[i] = hal::JointCommand{0.0, 0.0, 0.0, config_.kd_Nms_per_rad[i], 0.0};
  }
}

Status HoldPosture::Step(const hal::SensorFrame& sensors, double t_s, hal::CommandFrame* out) {
  if (phase_ == Phase::kUnconfigured) {
    *out = hal::CommandFrame{};
    return Status::kNotReady;
  }
  if (!std::isfinite(t_s)) {
    *out = last_;
    return Status::kInvalidInput;
  }
  if (sensors.num_joints != config_.num_joints) {
    if (phase_ == Phase::kWaiting) {
      *out = hal::CommandFrame{};
      out->motors_enabled = false;
    } else {
      CommandHold(out);
    }
    last_ = *out;
    return Status::kInvalidInput;
  }
  Status status = Status::kOk;
  if (phase_ == Phase::kWaiting) {
    bool all_valid = true;
    bool finite = true;
    for (std::size_t i = 0; i < config_.num_joints; ++i) {
      all_valid = all_valid && sensors.joints[i].freshness.valid;
      finite = finite && std::isfinite(sensors.joints[i].q_rad);
    }
    if (all_valid && !finite) status = Status::kInvalidInput;
    if (all_valid && finite) {
      for (std::size_t i = 0; i < config_.num_joints; ++i) {
        q_start_rad_[i] = Clamp(sensors.joints[i].q_rad, config_.q_lower_rad[i], config_.q_upper_rad[i]);
      }
      t_start_s_ = t_s;
      phase_ = config_.ramp_s > 0.0 ? Phase::kRamping : Phase::kHolding;
    }
  }
  if (phase_ == Phase::kWaiting) {
    CommandDamping(out);
  } else if (phase_ == Phase::kRamping) {
    const double s = Clamp((t_s - t_start_s_) / config_.ramp_s, 0.0, 1.0);
    const double w = s * s * (3.0 - 2.0 * s);              // smoothstep position
    const double dw = 6.0 * s * (1.0 - s) / config_.ramp_s;  // its time derivative, 1/s
    CommandHold(out);
    for (std::size_t i = 0; i < config_.num_joints; ++i) {
      const double delta = config_.q_nominal_rad[i] - q_start_rad_[i];
      out->joints[i].q_rad = q_start_rad_[i] + w * delta;
      out->joints[i].qd_radps = dw * delta;
    }
    if (s >= 1.0) phase_ = Phase::kHolding;
  } else {
    CommandHold(out);
  }
  last_ = *out;
  return status;
}

}  // namespace fw::behaviour
