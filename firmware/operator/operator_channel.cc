// operator_channel.cc: the robot side of the operator channel (checks, latches, heartbeat, status).
#include "firmware/operator/operator_channel.h"

namespace fw::op {

const char* ChannelStateName(ChannelState state) {
  switch (state) {
    case ChannelState::kNoOperator: return "no_operator";
    case ChannelState::kActive: return "active";
    case ChannelState::kLocked: return "locked";
    case ChannelState::kEstop: return "estop";
  }
  return "unknown";
}

const char* StopReasonName(StopReason reason) {
  switch (reason) {
    case StopReason::kNone: return "none";
    case StopReason::kHeartbeat: return "heartbeat";
    case StopReason::kEstop: return "estop";
    case StopReason::kSafetyMonitor: return "safety_monitor";
  }
  return "unknown";
}

const char* CommandResultName(CommandResult result) {
  switch (result) {
    case CommandResult::kNone: return "none";
    case CommandResult::kAccepted: return "accepted";
    case CommandResult::kRefusedLocked: return "refused_locked";
    case CommandResult::kRefusedNotReady: return "refused_not_ready";
    case CommandResult::kRefusedInvalid: return "refused_invalid";
    case CommandResult::kResetRefused: return "reset_refused";
  }
  return "unknown";
}

Status OperatorChannel::Configure(const ChannelConfig& config, hal::OperatorLink* link, OperatorTarget* target) {
  configured_ = false;
  if (link == nullptr || target == nullptr || !config.key.set() || config.heartbeat_timeout_cycles == 0) {
    return Status::kInvalidInput;
  }
  config_ = config;
  link_ = link;
  target_ = target;
  configured_ = true;
  Reset();
  return Status::kOk;
}

void OperatorChannel::Reset() {
  state_ = ChannelState::kNoOperator;
  stop_reason_ = StopReason::kNone;
  last_seq_ = 0;
  last_command_seq_ = 0;
  last_heard_cycle_ = 0;
  status_seq_ = 0;
  last_type_ = 0;
  last_result_ = CommandResult::kNone;
  last_status_ = Status::kNotReady;
  last_saturated_ = 0;
  stats_ = ChannelStats{};
  report_ = StatusReport{};
}

void OperatorChannel::Reject(RejectReason reason) {
  ++stats_.rejected;
  ++stats_.rejects[static_cast<std::size_t>(reason)];
}

void OperatorChannel::Lock(StopReason reason, double t_s) {
  if (state_ == ChannelState::kEstop) return;  // the e-stop latch is the stronger one
  state_ = reason == StopReason::kEstop ? ChannelState::kEstop : ChannelState::kLocked;
  stop_reason_ = reason;
  IgnoreStatus(target_->HoldStill(t_s), "a refused hold leaves the behaviour as it is; the latch holds anyway");
}

void OperatorChannel::Poll(std::uint64_t cycle, hal::TimeNs t_ns, const RobotSafety& safety) {
  if (!configured_) return;
  const double t_s = static_cast<double>(t_ns) * 1e-9;
  if (safety.monitor_tripped && state_ != ChannelState::kLocked && state_ != ChannelState::kEstop) {
    Lock(StopReason::kSafetyMonitor, t_s);
  }
  std::size_t taken = 0;
  for (; taken < kMaxDatagramsPerCycle; ++taken) {
    std::size_t n = 0;
    const Status s = link_->Receive(rx_.data(), rx_.size(), &n);
    if (s == Status::kWouldBlock || s == Status::kUnavailable) break;
    ++stats_.datagrams;
    if (s == Status::kCapacityExceeded) {
      Reject(RejectReason::kTooLong);
      continue;
    }
    if (s != Status::kOk) break;
    Handle(rx_.data(), n, cycle, t_s, safety);
  }
  if (taken == kMaxDatagramsPerCycle) ++stats_.over_budget_cycles;

  // Heartbeat: more than the timeout without an authenticated command.
  if (state_ == ChannelState::kActive && cycle > last_heard_cycle_ + config_.heartbeat_timeout_cycles) {
    Lock(StopReason::kHeartbeat, t_s);
    ++stats_.heartbeat_stops;
    stats_.heartbeat_stop_cycle = cycle;
  }
  if (config_.status_period_cycles > 0 && cycle % config_.status_period_cycles == 0) SendStatus(cycle, t_ns, safety);
}

void OperatorChannel::Handle(const std::uint8_t* data, std::size_t n, std::uint64_t cycle, double t_s,
                             const RobotSafety& safety) {
  Frame frame;
  RejectReason r = VerifyFrame(data, n, config_.key, &frame);
  if (r != RejectReason::kNone) return Reject(r);
  if (!IsCommandType(frame.type)) return Reject(RejectReason::kBadType);
  if (frame.seq <= last_seq_) return Reject(RejectReason::kOldSequence);
  // Authenticated and fresh: the sequence is used up even when a value is bad, and the operator
  // has been heard (a malformed but authentic command still proves the link is alive).
  last_seq_ = frame.seq;
  last_heard_cycle_ = cycle;
  if (state_ == ChannelState::kNoOperator) state_ = ChannelState::kActive;
  Command c;
  r = DecodeCommand(frame, &c);
  if (r != RejectReason::kNone) return Reject(r);
  ++stats_.authenticated;
  const CommandResult result = Act(c, t_s, safety);
  ++stats_.results[static_cast<std::size_t>(result)];
  // The status reports the last command other than a heartbeat (heartbeats would hide it).
  if (c.type != MessageType::kHeartbeat) {
    last_command_seq_ = frame.seq;
    last_type_ = frame.type;
    last_result_ = result;
  }
}

CommandResult OperatorChannel::Act(const Command& c, double t_s, const RobotSafety& safety) {
  if (c.type != MessageType::kHeartbeat) last_status_ = Status::kOk;  // Motion() replaces it
  switch (c.type) {
    case MessageType::kHeartbeat: return CommandResult::kAccepted;
    case MessageType::kEstop:
    {
      const bool already = state_ == ChannelState::kEstop;
      Lock(StopReason::kEstop, t_s);
      if (!already) stats_.estop_cycle = last_heard_cycle_;
      return CommandResult::kAccepted;
    }
    case MessageType::kReset:
      if (safety.monitor_tripped) return CommandResult::kResetRefused;
      if (state_ == ChannelState::kEstop) target_->Restart();
      state_ = ChannelState::kActive;
      stop_reason_ = StopReason::kNone;
      return CommandResult::kAccepted;
    default: break;
  }
  if (state_ != ChannelState::kActive) return CommandResult::kRefusedLocked;
  return Motion(c, t_s);
}

CommandResult OperatorChannel::Motion(const Command& c, double t_s) {
  ++stats_.motion_commands;
  walking::CommandCheck check;
  Status s = Status::kOk;
  motion_.footsteps.Clear();
  motion_.velocity = walking::VelocityCommand{};
  motion_.distance_m = 0.0;
  switch (c.type) {
    case MessageType::kStand:
      motion_.kind = walking::MotionKind::kStand;
      s = target_->Walk(motion_, &check);
      break;
    case MessageType::kStop:
      s = target_->HoldStill(t_s);
      break;
    case MessageType::kWalkVelocity:
      motion_.kind = walking::MotionKind::kWalkVelocity;
      motion_.velocity = walking::VelocityCommand{c.vx_mps, c.vy_mps, c.wz_radps, c.step_time_s};
      motion_.distance_m = c.distance_m;
      s = target_->Walk(motion_, &check);
      break;
    case MessageType::kFootsteps:
      motion_.kind = walking::MotionKind::kWalkFootsteps;
      for (std::size_t i = 0; i < c.num_steps; ++i) {
        walking::FootstepTarget step;
        step.pose.pos_m = Vec3(c.steps[i].x_m, c.steps[i].y_m, c.steps[i].z_m);
        step.pose.yaw_rad = c.steps[i].yaw_rad;
        step.side = c.steps[i].side == 0 ? walking::FootSide::kLeft : walking::FootSide::kRight;
        step.duration_s = c.steps[i].duration_s;
        IgnoreStatus(motion_.footsteps.PushBack(step), "num_steps <= kMaxWireFootsteps < the list's capacity");
      }
      s = target_->Walk(motion_, &check);
      break;
    case MessageType::kReach:
      s = target_->Reach(c.reach, t_s);
      break;
    default: return CommandResult::kRefusedInvalid;
  }
  last_status_ = s;
  last_saturated_ = check.saturated;
  if (s == Status::kOk) return CommandResult::kAccepted;
  if (s == Status::kNotReady) return CommandResult::kRefusedNotReady;
  return CommandResult::kRefusedInvalid;
}

void OperatorChannel::SendStatus(std::uint64_t cycle, hal::TimeNs t_ns, const RobotSafety& safety) {
  StatusReport& r = report_;
  r = StatusReport{};
  target_->Summarise(&r);
  r.cycle = cycle;
  r.t_ns = t_ns;
  r.last_command_seq = last_command_seq_;
  r.startup = safety.startup;
  r.channel_state = static_cast<std::uint8_t>(state_);
  r.stop_reason = static_cast<std::uint8_t>(stop_reason_);
  r.trip_reason = safety.trip_reason;
  r.last_command_type = last_type_;
  r.last_command_result = static_cast<std::uint8_t>(last_result_);
  r.last_command_status = static_cast<std::uint8_t>(last_status_);
  r.saturated = last_saturated_;
  r.accepted = static_cast<std::uint32_t>(stats_.results[static_cast<std::size_t>(CommandResult::kAccepted)]);
  for (std::size_t i = 1; i < kNumRejectReasons; ++i) r.counters[i] = static_cast<std::uint32_t>(stats_.rejects[i]);
  r.counters[kOverBudgetSlot] = static_cast<std::uint32_t>(stats_.over_budget_cycles);
  r.counters[static_cast<std::size_t>(RejectReason::kWrongPeer)] =
      static_cast<std::uint32_t>(link_->Counters().wrong_peer);
  for (auto res : {CommandResult::kRefusedLocked, CommandResult::kRefusedNotReady, CommandResult::kRefusedInvalid,
                   CommandResult::kResetRefused}) {
    r.counters[CounterSlot(res)] = static_cast<std::uint32_t>(stats_.results[static_cast<std::size_t>(res)]);
  }
  std::size_t n = 0;
  if (EncodeStatus(r, ++status_seq_, config_.key, tx_.data(), tx_.size(), &n) != Status::kOk ||
      link_->Send(tx_.data(), n) != Status::kOk) {
    ++stats_.status_send_errors;
    return;
  }
  ++stats_.status_sent;
}

}  // namespace fw::op
