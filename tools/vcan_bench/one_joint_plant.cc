// one_joint_plant.cc: the bench's motor-and-load joint and its frame-driven actuator tick.
#include "tools/vcan_bench/one_joint_plant.h"

#include <cmath>

namespace fw::vcan_bench {

OneJointParams PlantForActuator(const drivers::MitRanges& ranges) {
  const double peak = std::fmax(std::fabs(ranges.tau_min_Nm), std::fabs(ranges.tau_max_Nm));
  OneJointParams p;
  p.inertia_kgm2 = 0.002 * peak;
  p.viscous_Nms = 0.002 * peak;
  p.load_Nm = 0.05 * peak;
  p.q0_rad = 0.05;
  return p;
}

void OneJointPlant::DriveImplicit(double v_target_radps, double gain_Nms, double max_Nm) {
  implicit_ = true;
  v_target_radps_ = v_target_radps;
  gain_Nms_ = gain_Nms;
  max_Nm_ = max_Nm;
}

void OneJointPlant::DriveTorque(double tau_Nm) {
  implicit_ = false;
  drive_Nm_ = tau_Nm;
}

void OneJointPlant::Step(double h) {
  const double J = params_.inertia_kgm2;
  const double b = params_.viscous_Nms;
  const double v = qd_radps_;
  double tau = drive_Nm_;
  double v_next = 0.0;
  bool fixed_torque = !implicit_;
  if (implicit_) {
    v_next = (J / h * v + gain_Nms_ * v_target_radps_ - params_.load_Nm) / (J / h + gain_Nms_ + b);
    tau = gain_Nms_ * (v_target_radps_ - v_next);
    if (tau > max_Nm_ || tau < -max_Nm_) {
      tau =
          tau > max_Nm_ ? max_Nm_ : -max_Nm_;  // saturated: the torque is fixed, friction implicit
      fixed_torque = true;
    }
  }
  if (fixed_torque) v_next = (J / h * v + tau - params_.load_Nm) / (J / h + b);
  qd_radps_ = v_next;
  q_rad_ += h * v_next;
  tau_Nm_ = tau;
}

sim::devices::MitActuatorConfig BenchActuatorConfig(const drivers::DeviceWiring& wiring,
                                                    const drivers::BusConfig& bus,
                                                    std::uint16_t reply_id) {
  sim::devices::MitActuatorConfig c;
  c.wiring = wiring;
  c.bus = bus;
  c.reply_id = reply_id;
  c.effort_limit_Nm = wiring.ranges.tau_max_Nm;
  c.implicit_law = true;
  c.latency_ticks = 0;
  c.encoder_bits = 0;
  return c;
}

sim::devices::FrameUse AnswerFrame(const hal::CanFrame& frame, double dt_s,
                                   sim::devices::MitActuator* actuator, OneJointPlant* plant,
                                   sim::devices::FrameOutbox* out) {
  const sim::devices::FrameUse use = actuator->Receive(frame);
  if (use != sim::devices::FrameUse::kAccepted) return use;
  actuator->BeginTick();
  actuator->BeforeStep(dt_s);
  plant->Step(dt_s);
  actuator->AfterStep();
  actuator->Reply(dt_s, out);
  return use;
}

}  // namespace fw::vcan_bench
