// mit_actuator.cc: the simulated MIT actuator (wire side and impedance law).
#include "sim_host/devices/mit_actuator.h"

#include <cmath>
#include <cstring>

namespace fw::sim::devices {
namespace {

double Clamp(double x, double limit) { return x > limit ? limit : (x < -limit ? -limit : x); }

}  // namespace

std::string CheckMitActuatorConfig(const MitActuatorConfig& c) {
  if (c.wiring.can_id == 0 || c.wiring.can_id > 255) return "actuator id must be 1..255";
  if (!(c.effort_limit_Nm > 0.0) || !std::isfinite(c.effort_limit_Nm))
    return "effort limit must be finite and > 0";
  if (c.latency_ticks < 0 || c.latency_ticks > kMaxLatencyTicks) return "latency must be 0..8 ticks";
  if (c.encoder_bits < 0 || c.encoder_bits > 52) return "encoder bits must be 0 (ideal) or 1..52";
  if (!std::isfinite(c.command_offset_Nm) || !std::isfinite(c.sensor_offset_Nm)) return "torque offsets must be finite";
  return "";
}

MitActuator::MitActuator(const MitActuatorConfig& config, JointPlant* plant)
    : config_(config),
      plant_(plant),
      lsb_rad_(config.encoder_bits > 0 ? 2.0 * M_PI / std::ldexp(1.0, config.encoder_bits) : 0.0),
      wire_(config.fault_seed) {}

double MitActuator::Encoder() const {
  const double q = plant_->position_rad();
  return (lsb_rad_ > 0.0 ? std::nearbyint(q / lsb_rad_) * lsb_rad_ : q) - zero_offset_rad_;
}

FrameUse MitActuator::Receive(const hal::CanFrame& f) {
  if (f.id != config_.wiring.can_id || f.extended()) return FrameUse::kNotAddressed;
  drivers::MitDecodedCommand d;
  if (drivers::DecodeMitCommand(f.data.data(), f.len, config_.wiring.ranges, &d) !=
      Status::kOk) {
    ++bad_frames_;
    return FrameUse::kMalformed;
  }
  ++frames_received_;
  ++replies_due_;
  last_kind_ = d.kind;
  switch (d.kind) {
    case drivers::MitFrameKind::kEnterMotorMode:
      pending_motor_on_ = true;
      break;
    case drivers::MitFrameKind::kExitMotorMode:
      pending_motor_on_ = false;
      break;
    case drivers::MitFrameKind::kSetZero: {  // the present position becomes 0
      const double reading = Encoder();
      zero_offset_rad_ += reading;
      if (have_prev_) {
        q_enc_prev_step_ -= reading;
        q_at_last_reply_ -= reading;
      }
      break;
    }
    case drivers::MitFrameKind::kCommand:
      received_ = d.cmd;
      received_command_ = true;
      last_command_ = d.cmd;
      break;
  }
  return FrameUse::kAccepted;
}

void MitActuator::BeginTick() {
  motor_on_ = pending_motor_on_;
  if (config_.latency_ticks > 0) {
    const std::size_t slot = static_cast<std::size_t>(pending_head_);
    if (pending_valid_[slot]) {
      active_ = pending_[slot];
      active_valid_ = true;
    }
    pending_[slot] = received_;
    pending_valid_[slot] = received_command_;
    pending_head_ = (pending_head_ + 1) % config_.latency_ticks;
  } else if (received_command_) {
    active_ = received_;
    active_valid_ = true;
  }
  received_command_ = false;
  if (!motor_on_) {
    active_valid_ = false;
    pending_valid_.fill(false);
  }
  if (!have_prev_) {
    q_enc_prev_step_ = Encoder();
    q_at_last_reply_ = q_enc_prev_step_;
    have_prev_ = true;
  }
}

void MitActuator::BeforeStep(double h) {
  const double q = Encoder();
  bool implicit_step = false;
  double tau = 0.0;
  if (motor_on_ && active_valid_) {
    const hal::JointCommand& c = active_;
    const double tau_ff = c.tau_ff_Nm + config_.command_offset_Nm;
    if (config_.implicit_law && c.kd_Nms_per_rad + h * c.kp_Nm_per_rad > 1e-9) {
      const double kd_eff = c.kd_Nms_per_rad + h * c.kp_Nm_per_rad;
      const double v_target =
          (c.kp_Nm_per_rad * (c.q_rad - q) + c.kd_Nms_per_rad * c.qd_radps + tau_ff) / kd_eff;
      plant_->DriveImplicit(v_target, kd_eff, config_.effort_limit_Nm);
      implicit_step = true;
    } else {
      const double qd = (q - q_enc_prev_step_) / h;
      tau = Clamp(
          c.kp_Nm_per_rad * (c.q_rad - q) + c.kd_Nms_per_rad * (c.qd_radps - qd) + tau_ff,
          config_.effort_limit_Nm);
    }
  }
  if (!implicit_step) plant_->DriveTorque(tau);
  tau_applied_ = tau;
  q_enc_prev_step_ = q;
}

void MitActuator::AfterStep() { tau_applied_ = plant_->applied_torque_Nm(); }

void MitActuator::Reply(double tick_dt_s, FrameOutbox* out) {
  const double q = Encoder();
  const double qd = (q - q_at_last_reply_) / tick_dt_s;
  q_at_last_reply_ = q;
  for (; replies_due_ > 0; --replies_due_) {
    std::array<std::uint8_t, drivers::kMitReplyLen> payload{};
    IgnoreStatus(drivers::EncodeMitReply(
                     drivers::MitReply{static_cast<std::uint8_t>(config_.wiring.can_id), q, qd,
                                       tau_applied_ + config_.sensor_offset_Nm},
                     config_.wiring.ranges, &payload),
                 "a non-finite plant state goes out as the range-middle codes the codec defines");
    hal::CanFrame f = drivers::FrameForBus(config_.bus, config_.reply_id, drivers::kMitReplyLen);
    std::memcpy(f.data.data(), payload.data(), payload.size());
    if (!wire_.Transmit(&f)) continue;
    out->Push(f);
    ++replies_sent_;
  }
}

}  // namespace fw::sim::devices
