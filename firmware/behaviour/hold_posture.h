// hold_posture.h: the "freeze" behaviour: hold a nominal posture with joint impedance (the safe
// mode every later controller falls back to).
#pragma once

#include <array>
#include <cstdint>

#include "hal/status.h"
#include "hal/command_frame.h"
#include "hal/robot_io_limits.h"
#include "hal/sensor_frame.h"

namespace fw::behaviour {

// Plain configuration, one entry per joint in the robot description's joint order.
struct HoldPostureConfig {
  std::uint16_t num_joints = 0;
  std::array<double, hal::kMaxJoints> q_nominal_rad{};   // the posture to hold
  std::array<double, hal::kMaxJoints> kp_Nm_per_rad{};   // impedance gains (thesis Eq. 1.1)
  std::array<double, hal::kMaxJoints> kd_Nms_per_rad{};
  std::array<double, hal::kMaxJoints> q_lower_rad{};     // joint limits; the nominal posture
  std::array<double, hal::kMaxJoints> q_upper_rad{};     //   and every target stay inside
  // Time to move from the posture measured at entry to the nominal one (smoothstep), s.
  // 0 jumps at once.
  double ramp_s = 1.0;
};

// Each tick: commands q_d, qd_d and the gains for every joint; tau_ff = 0. Phases:
//   waiting  - until every joint has reported once: damping only (kp = 0, q_d = qd_d = 0);
//   ramping  - q_d follows a smoothstep from the measured entry posture (clamped into the
//              limits) to the nominal posture over ramp_s, qd_d its derivative;
//   holding  - q_d = nominal, qd_d = 0.
// The impedance law runs on the actuators, so ramping and holding need no measurements: stale
// joints are commanded as usual (the drivers flag them in the SensorFrame).
class HoldPosture {
 public:
  enum class Phase : std::uint8_t { kUnconfigured, kWaiting, kRamping, kHolding };

  // kOk; kInvalidInput for num_joints > kMaxJoints, a non-finite value, lower > upper, a nominal
  // posture outside the limits, negative gains or ramp. On error the behaviour is unconfigured.
  Status Configure(const HoldPostureConfig& config);
  // Starts over (waiting for joints) with the same configuration; nothing when unconfigured.
  void Reset();

  // One tick at time t_s (s, monotonic). Returns:
  //   kOk;
  //   kNotReady when unconfigured (out: motors disabled, no joints);
  //   kInvalidInput when sensors.num_joints differs from the configuration (out: motors
  //     disabled before the ramp started, else the nominal hold), when t_s is not finite (out:
  //     the previous command), or when a measured entry posture is not finite (keeps waiting).
  Status Step(const hal::SensorFrame& sensors, double t_s, hal::CommandFrame* out);

  Phase phase() const { return phase_; }

 private:
  void CommandHold(hal::CommandFrame* out) const;
  void CommandDamping(hal::CommandFrame* out) const;

  HoldPostureConfig config_;
  bool configured_ = false;
  Phase phase_ = Phase::kUnconfigured;
  std::array<double, hal::kMaxJoints> q_start_rad_{};
  double t_start_s_ = 0.0;
  hal::CommandFrame last_;
};

}  // namespace fw::behaviour
