// safety_monitor.h: trips on a stale actuator, a bus in bus-off, a non-finite sensor value or a
// controller that stopped (a detected fall) and then commands every actuator into damping (zero
// stiffness, positive damping, no feed-forward).
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "hal/status.h"
#include "hal/can_bus.h"
#include "hal/command_frame.h"
#include "hal/robot_io_limits.h"
#include "hal/sensor_frame.h"

namespace fw::app {

enum class TripReason : std::uint8_t { kNone = 0, kStaleActuator, kBusOff, kNonFiniteSensor, kControllerStop };

// Short lower-case name ("stale_actuator", ...); never null.
const char* TripReasonName(TripReason reason);

struct SafetyConfig {
  std::uint16_t num_joints = 0;
  // A joint trips the monitor when its missed_cycles exceeds this (more than N cycles stale).
  std::uint16_t stale_limit_cycles = 5;
  std::array<double, hal::kMaxJoints> damping_kd_Nms_per_rad{};  // > 0 each
};

// What tripped, first cause only (the trip latches until Reset).
struct TripInfo {
  TripReason reason = TripReason::kNone;
  // joint (stale, non-finite joint value), bus (bus-off); -1 IMU, -2/-3 left/right foot; the
  // controller's stop reason (controller::FallReason) for kControllerStop.
  int index = -1;
  std::uint64_t cycle = 0;   // cycle in which the trip was detected
};

// Checks once per cycle, after the drivers closed the cycle and before commands are sent, so a
// fault detected in cycle k changes the commands of cycle k ("within one cycle").
class SafetyMonitor {
 public:
  // kOk; kInvalidInput for num_joints > kMaxJoints, a zero stale limit, or a damping gain that
  // is not finite and positive.
  Status Configure(const SafetyConfig& config);
  void Reset();

  // Evaluates this cycle. Stale joints count only when `armed` (after start-up, when every
  // actuator has answered once); bus-off and non-finite values always count. Returns true
  // while tripped (latched). Also counts stale onsets (a joint crossing the limit) whether or
  // not the monitor has tripped already.
  bool Check(const hal::SensorFrame& sensors, std::span<const hal::BusState> bus_states,
             std::uint64_t cycle, bool armed);

  // Overwrites *cmd with the damping command for every configured joint:
  // kp = 0, kd = damping gain, tau_ff = 0, q_d = 0, qd_d = 0 (motors stay enabled).
  void ApplyDamping(hal::CommandFrame* cmd) const;

  // The controller stopped itself (reason: its code): trips at once (latched like the others).
  void ControllerStopped(int reason, std::uint64_t cycle) { Trip(TripReason::kControllerStop, reason, cycle); }

  bool tripped() const { return trip_.reason != TripReason::kNone; }
  const TripInfo& trip() const { return trip_; }
  // Joints that went over the stale limit (each onset counts once until the joint answers).
  std::uint64_t stale_events() const { return stale_events_; }
  // First cycle in which `joint` went over the limit (0 if never), for the report.
  std::uint64_t first_stale_cycle(std::size_t joint) const { return first_over_cycle_[joint]; }

 private:
  void Trip(TripReason reason, int index, std::uint64_t cycle);

  SafetyConfig config_;
  bool configured_ = false;
  TripInfo trip_;
  std::uint64_t stale_events_ = 0;
  std::array<bool, hal::kMaxJoints> over_{};
  std::array<std::uint64_t, hal::kMaxJoints> first_over_cycle_{};
};

}  // namespace fw::app
