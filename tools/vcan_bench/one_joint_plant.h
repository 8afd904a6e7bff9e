// one_joint_plant.h: the vcan bench's joint behind each emulated actuator (a motor and a load,
// J qdd = tau - b qd - load, backward Euler), a JointPlant of the device library, and the
// bench's frame-driven tick: every frame an actuator accepts advances its joint by one step.
#pragma once

#include "drivers/mit_protocol.h"
#include "hal/can_frame.h"
#include "sim_host/devices/frame_outbox.h"
#include "sim_host/devices/mit_actuator.h"
#include "sim_host/devices/plant.h"

namespace fw::vcan_bench {

struct OneJointParams {
  double inertia_kgm2 = 0.5;  // link inertia about the joint axis
  double viscous_Nms = 1.0;   // joint friction, N m s/rad
  double load_Nm = 0.0;       // constant load (gravity-like), N m
  double q0_rad = 0.0;        // position at power-up
};

// A plant sized for an actuator: inertia grows with the torque class (0.002 kg m^2 per N m of
// peak torque: 0.05 for 25 N m wrist motors, 1.8 for 900 N m leg joints), a load of 5 % of the
// peak torque, viscous friction of 0.2 % of peak torque per rad/s, start posture 0.05 rad.
OneJointParams PlantForActuator(const drivers::MitRanges& ranges);

// Backward Euler over a step h: the implicit law tau = g (v_t - v') gives
// v' = (J/h v + g v_t - load) / (J/h + g + b); when |tau| exceeds the limit the torque is fixed
// at the limit and v' = (J/h v + tau - load) / (J/h + b), as for a plain torque.
class OneJointPlant final : public sim::devices::JointPlant {
 public:
  explicit OneJointPlant(const OneJointParams& params) : params_(params), q_rad_(params.q0_rad) {}
  double position_rad() const override { return q_rad_; }
  double velocity_radps() const override { return qd_radps_; }
  void DriveImplicit(double v_target_radps, double gain_Nms, double max_Nm) override;
  void DriveTorque(double tau_Nm) override;
  double applied_torque_Nm() const override { return tau_Nm_; }
  void Step(double h_s);
  const OneJointParams& params() const { return params_; }

 private:
  OneJointParams params_;
  double q_rad_;
  double qd_radps_ = 0.0;
  bool implicit_ = false;
  double v_target_radps_ = 0.0, gain_Nms_ = 0.0, max_Nm_ = 0.0;
  double drive_Nm_ = 0.0;  // the fixed torque of DriveTorque
  double tau_Nm_ = 0.0;    // applied in the last step
};

// The actuator configuration the bench uses for a wired actuator: the implicit law, no latency,
// an ideal encoder, saturation at the top of its torque range.
sim::devices::MitActuatorConfig BenchActuatorConfig(const drivers::DeviceWiring& wiring,
                                                    const drivers::BusConfig& bus,
                                                    std::uint16_t reply_id);

// One frame to one bench actuator: when it accepts the frame, one tick of dt_s (BeginTick, one
// step of its plant, the reply into *out).
sim::devices::FrameUse AnswerFrame(const hal::CanFrame& frame, double dt_s,
                                   sim::devices::MitActuator* actuator, OneJointPlant* plant,
                                   sim::devices::FrameOutbox* out);

}  // namespace fw::vcan_bench
