// operator_channel.h: the robot side of the operator channel, polled once per control cycle by
// the robot runtime (firmware/app/robot_runtime.h): takes at most kMaxDatagramsPerCycle
// datagrams from the link, drops and counts by reason everything that is not an authenticated,
// fresh, well-formed command, acts on the rest, runs the heartbeat and the safety latches, and
// sends a status report every status_period_cycles. Heap-free, no sockets (the link is a HAL
// interface), no clock (time and cycle come in).
//
//   OperatorChannel ch;  ch.Configure(config, &link, &target);       // key, timeout, period
//   every cycle, before the controller step:  ch.Poll(cycle, t_ns, robot_safety);
//   after the step:  if (ch.damping_requested()) apply the damping command (e-stop latch)
//
// Safety semantics (the ticks are control cycles; tests/firmware/operator):
// - Heartbeat: every authenticated command refreshes it. Once an operator has been heard, more
//   than heartbeat_timeout_cycles cycles without one is a heartbeat stop in the cycle the timeout
//   passes (cycle of the last message + timeout + 1): HoldStill (walking: finish the step and
//   stand; manipulation: hold the hands), then motion commands are refused until a reset.
// - E-stop: damping from the cycle the message is polled in (the runtime overrides that cycle's
//   commands), latched until a reset, which restarts the controller from its start-up mode.
// - A safety monitor trip (or the controller stopping itself) locks motion too; a reset is then
//   refused while the monitor stays tripped (its latch is for life: restart fw-robot).
// - Locked: heartbeats, e-stop and reset are still taken; every other command is refused.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/operator/hmac_sha256.h"
#include "firmware/operator/operator_message.h"
#include "firmware/operator/operator_target.h"
#include "hal/operator_link.h"
#include "hal/status.h"
#include "hal/time.h"

namespace fw::op {

// Datagrams handled per cycle at most (cost bound under a flood: each costs one HMAC over at
// most 808 bytes). Further ones wait in the socket buffer (the kernel drops beyond it).
inline constexpr std::size_t kMaxDatagramsPerCycle = 8;

enum class ChannelState : std::uint8_t {
  kNoOperator = 0,  // nothing authenticated heard yet (no heartbeat expected)
  kActive,          // commands are taken
  kLocked,          // a safety stop happened (stop_reason): motion refused until a reset
  kEstop,           // e-stop latched: damping, motion refused until a reset
};
const char* ChannelStateName(ChannelState state);

enum class StopReason : std::uint8_t { kNone = 0, kHeartbeat, kEstop, kSafetyMonitor };
const char* StopReasonName(StopReason reason);

// The outcome of an authenticated command.
enum class CommandResult : std::uint8_t {
  kNone = 0,
  kAccepted,
  kRefusedLocked,    // motion after a safety stop, before a reset
  kRefusedNotReady,  // the behaviour cannot take it now (not whole-body yet, other behaviour)
  kRefusedInvalid,   // the behaviour's validation rejected it
  kResetRefused,     // reset while the safety monitor is tripped
};
const char* CommandResultName(CommandResult result);
// StatusReport::counters slots: [0, kNumRejectReasons) RejectReason (slot 0: cycles that hit
// kMaxDatagramsPerCycle), then one per refusal from kRefusedLocked on.
inline constexpr std::size_t kRefusalSlot0 = kNumRejectReasons;
inline constexpr std::size_t kOverBudgetSlot = 0;
inline constexpr std::size_t CounterSlot(CommandResult r) {
  return kRefusalSlot0 + static_cast<std::size_t>(r) - static_cast<std::size_t>(CommandResult::kRefusedLocked);
}
static_assert(CounterSlot(CommandResult::kResetRefused) < kNumCounterSlots);

struct ChannelConfig {
  HmacKey key;                                  // pre-shared (required)
  std::uint32_t heartbeat_timeout_cycles = 200; // 0.2 s at 1 kHz
  std::uint32_t status_period_cycles = 20;      // 50 Hz at 1 kHz; 0: no status
};

// What the runtime tells the channel each cycle.
struct RobotSafety {
  bool monitor_tripped = false;
  std::uint8_t trip_reason = 0;  // app::TripReason
  std::uint8_t startup = 0;      // app::StartupState
};

struct ChannelStats {
  std::uint64_t datagrams = 0;        // taken from the link
  std::uint64_t authenticated = 0;    // passed framing, MAC, sequence and values
  std::uint64_t rejected = 0;         // sum of the reject counters
  std::array<std::uint64_t, kNumRejectReasons> rejects{};
  std::array<std::uint64_t, 6> results{};  // by CommandResult
  std::uint64_t over_budget_cycles = 0;
  std::uint64_t status_sent = 0;
  std::uint64_t status_send_errors = 0;
  std::uint64_t heartbeat_stops = 0;
  std::uint64_t heartbeat_stop_cycle = 0;  // cycle of the last heartbeat stop (0: none)
  std::uint64_t estop_cycle = 0;           // cycle the last e-stop was polled in (0: none)
  std::uint64_t motion_commands = 0;       // commands passed on to the target (accepted or not)
};

class OperatorChannel {
 public:
  // kOk; kInvalidInput for a null link or target, an unset key or a zero heartbeat timeout.
  Status Configure(const ChannelConfig& config, hal::OperatorLink* link, OperatorTarget* target);
  // Forgets the session (sequence, latches, counters) with the same configuration.
  void Reset();

  // One cycle: link -> checks -> commands, heartbeat, latches, status. Does nothing unconfigured.
  void Poll(std::uint64_t cycle, hal::TimeNs t_ns, const RobotSafety& safety);

  // True while the e-stop latch holds: the runtime sends the damping command.
  bool damping_requested() const { return state_ == ChannelState::kEstop; }
  ChannelState state() const { return state_; }
  StopReason stop_reason() const { return stop_reason_; }
  const ChannelStats& stats() const { return stats_; }
  std::uint64_t last_seq() const { return last_seq_; }
  const StatusReport& last_status() const { return report_; }

 private:
  void Handle(const std::uint8_t* data, std::size_t n, std::uint64_t cycle, double t_s, const RobotSafety& safety);
  void Reject(RejectReason reason);
  CommandResult Act(const Command& c, double t_s, const RobotSafety& safety);
  CommandResult Motion(const Command& c, double t_s);
  void Lock(StopReason reason, double t_s);
  void SendStatus(std::uint64_t cycle, hal::TimeNs t_ns, const RobotSafety& safety);

  ChannelConfig config_;
  hal::OperatorLink* link_ = nullptr;
  OperatorTarget* target_ = nullptr;
  bool configured_ = false;
  ChannelState state_ = ChannelState::kNoOperator;
  StopReason stop_reason_ = StopReason::kNone;
  std::uint64_t last_seq_ = 0;          // last accepted sequence (any command)
  std::uint64_t last_command_seq_ = 0;  // ... of the last command other than a heartbeat
  std::uint64_t last_heard_cycle_ = 0;
  std::uint64_t status_seq_ = 0;
  std::uint8_t last_type_ = 0;
  CommandResult last_result_ = CommandResult::kNone;
  Status last_status_ = Status::kNotReady;
  std::uint32_t last_saturated_ = 0;
  ChannelStats stats_;
  StatusReport report_;
  std::array<std::uint8_t, kMaxMessageBytes> rx_{};
  std::array<std::uint8_t, kMaxMessageBytes> tx_{};
  walking::MotionCommand motion_;  // built here, not on the stack (64 footsteps)
};

}  // namespace fw::op
