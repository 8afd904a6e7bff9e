// emulated_devices.cc: MIT actuator emulation with a one-joint plant, static IMU and F/T sensors.
#include "tools/vcan_bench/emulated_devices.h"

#include <cmath>
#include <cstring>

#include "drivers/foot_ft_codec.h"
#include "drivers/imu_codec.h"

namespace fw::vcan_bench {

JointPlant PlantForActuator(const drivers::MitRanges& ranges) {
  const double peak = std::fmax(std::fabs(ranges.tau_min_Nm), std::fabs(ranges.tau_max_Nm));
  JointPlant p;
  p.inertia_kgm2 = 0.002 * peak;
  p.viscous_Nms = 0.002 * peak;
  p.load_Nm = 0.05 * peak;
  p.q0_rad = 0.05;
  return p;
}

EmulatedActuator::EmulatedActuator(const drivers::DeviceWiring& wiring, const drivers::BusConfig& bus,
                                   std::uint16_t reply_id, const JointPlant& plant, double dt_s)
    : wiring_(wiring), bus_(bus), reply_id_(reply_id), plant_(plant), dt_s_(dt_s), q_rad_(plant.q0_rad) {}

void EmulatedActuator::Step(const hal::JointCommand& cmd) {
  const double J = plant_.inertia_kgm2;
  const double b = plant_.viscous_Nms;
  const double h = dt_s_;
  const double q = q_rad_ - zero_rad_;
  const double v = qd_radps_;
  double v_next = 0.0;
  double tau = 0.0;
  if (motor_on_) {
    // Backward Euler on the linear law: stable for any gains at this step.
    const double kp = cmd.kp_Nm_per_rad;
    const double kd = cmd.kd_Nms_per_rad;
    v_next = (J / h * v + kp * (cmd.q_rad - q) + kd * cmd.qd_radps + cmd.tau_ff_Nm - plant_.load_Nm) /
             (J / h + kd + b + kp * h);
    tau = kp * (cmd.q_rad - (q + h * v_next)) + kd * (cmd.qd_radps - v_next) + cmd.tau_ff_Nm;
    const double tau_hi = wiring_.ranges.tau_max_Nm;
    const double tau_lo = wiring_.ranges.tau_min_Nm;
    if (tau > tau_hi || tau < tau_lo) {
      tau = tau > tau_hi ? tau_hi : tau_lo;  // saturated: the torque is fixed, friction implicit
      v_next = (J / h * v + tau - plant_.load_Nm) / (J / h + b);
    }
  } else {
    v_next = (J / h * v - plant_.load_Nm) / (J / h + b);
  }
  qd_radps_ = v_next;
  q_rad_ += h * v_next;
  tau_Nm_ = tau;
}

bool EmulatedActuator::Handle(const hal::CanFrame& frame, hal::CanFrame* reply) {
  ++frames_;
  drivers::MitDecodedCommand decoded;
  if (drivers::DecodeMitCommand(frame.data.data(), frame.len, wiring_.ranges, &decoded) != Status::kOk) {
    ++bad_frames_;
    return false;
  }
  last_kind_ = decoded.kind;
  switch (decoded.kind) {
    case drivers::MitFrameKind::kEnterMotorMode:
      motor_on_ = true;
      break;
    case drivers::MitFrameKind::kExitMotorMode:
      motor_on_ = false;
      Step(hal::JointCommand{});
      break;
    case drivers::MitFrameKind::kSetZero:
      zero_rad_ = q_rad_;
      break;
    case drivers::MitFrameKind::kCommand:
      last_ = decoded.cmd;
      Step(decoded.cmd);
      if (motor_on_ && decoded.cmd.kp_Nm_per_rad > 0.0) hold_error_rad_ = std::fabs(q_rad() - decoded.cmd.q_rad);
      break;
  }
  if (silenced_) return false;
  drivers::MitReply r;
  r.actuator_id = static_cast<std::uint8_t>(wiring_.can_id);
  r.q_rad = q_rad();
  r.qd_radps = qd_radps_;
  r.tau_Nm = tau_Nm_;
  std::array<std::uint8_t, drivers::kMitReplyLen> payload{};
  IgnoreStatus(drivers::EncodeMitReply(r, wiring_.ranges, &payload), "the emulated values are finite constants");
  *reply = drivers::FrameForBus(bus_, reply_id_, drivers::kMitReplyLen);
  std::memcpy(reply->data.data(), payload.data(), payload.size());
  ++replies_;
  return true;
}

EmulatedImu::EmulatedImu(const drivers::DeviceWiring& wiring, const drivers::BusConfig& bus)
    : wiring_(wiring), bus_(bus) {}

hal::CanFrame EmulatedImu::Sample(std::uint16_t time_us) {
  drivers::ImuSample s;
  s.sequence = sequence_++;
  s.sample_time_us = time_us;
  s.accel_mps2 = {0.0, 0.0, 9.81};
  std::array<std::uint8_t, drivers::kImuFrameLen> payload{};
  IgnoreStatus(drivers::EncodeImuFrame(s, &payload), "the emulated values are finite constants");
  hal::CanFrame f = drivers::FrameForBus(bus_, wiring_.can_id, drivers::kImuFrameLen);
  std::memcpy(f.data.data(), payload.data(), payload.size());
  return f;
}

EmulatedFootFt::EmulatedFootFt(const drivers::DeviceWiring& wiring, const drivers::BusConfig& bus,
                               double robot_mass_kg)
    : wiring_(wiring), bus_(bus), fz_N_(0.5 * robot_mass_kg * 9.81) {}

hal::CanFrame EmulatedFootFt::Sample(std::uint16_t time_us) {
  drivers::FootFtSample s;
  s.sequence = sequence_++;
  s.sample_time_us = time_us;
  s.force_N = {0.0, 0.0, fz_N_};
  std::array<std::uint8_t, drivers::kFootFtFrameLen> payload{};
  IgnoreStatus(drivers::EncodeFootFtFrame(s, &payload), "the emulated values are finite constants");
  hal::CanFrame f = drivers::FrameForBus(bus_, wiring_.can_id, drivers::kFootFtFrameLen);
  std::memcpy(f.data.data(), payload.data(), payload.size());
  return f;
}

}  // namespace fw::vcan_bench
