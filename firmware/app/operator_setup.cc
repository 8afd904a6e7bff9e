// operator_setup.cc: the operator channel's start-up (key, socket, channel) and its report lines.
#include "firmware/app/operator_setup.h"

#include <cstring>

#include "firmware/app/operator_key.h"

namespace fw::app {

Status SetUpOperatorChannel(const OperatorLinkConfig& config, double rate_hz, OperatorStack* stack, char* error,
                            std::size_t error_cap) {
  op::ChannelConfig cc;
  const Status key = LoadOperatorKeyFile(config.key_file.data(), &cc.key, error, error_cap);
  if (key != Status::kOk) return key;
  int err = 0;
  if (stack->link.Open(config.bind, config.peer, &err) != Status::kOk) {
    std::snprintf(error, error_cap, "operator bind %u.%u.%u.%u:%u: %s", (config.bind.addr >> 24) & 255u,
                  (config.bind.addr >> 16) & 255u, (config.bind.addr >> 8) & 255u, config.bind.addr & 255u,
                  config.bind.port, std::strerror(err));
    return Status::kUnavailable;
  }
  cc.heartbeat_timeout_cycles = HeartbeatTimeoutCycles(config, rate_hz);
  cc.status_period_cycles = StatusPeriodCycles(config, rate_hz);
  if (stack->channel.Configure(cc, &stack->link, &stack->target) != Status::kOk) {
    std::snprintf(error, error_cap, "operator channel: configuration rejected");
    return Status::kInvalidInput;
  }
  error[0] = '\0';
  return Status::kOk;
}

void WriteOperatorReport(std::FILE* out, const op::OperatorChannel& channel, const hal::OperatorLinkCounters& link) {
  const op::ChannelStats& s = channel.stats();
  std::fprintf(out, "operator_state=%s\noperator_stop_reason=%s\n", op::ChannelStateName(channel.state()),
               op::StopReasonName(channel.stop_reason()));
  std::fprintf(out, "operator_datagrams=%llu\noperator_authenticated=%llu\noperator_rejected=%llu\n",
               static_cast<unsigned long long>(s.datagrams), static_cast<unsigned long long>(s.authenticated),
               static_cast<unsigned long long>(s.rejected));
  for (std::size_t r = 1; r < op::kNumRejectReasons; ++r) {
    const unsigned long long n = r == static_cast<std::size_t>(op::RejectReason::kWrongPeer) ? link.wrong_peer : s.rejects[r];
    std::fprintf(out, "operator_rejected_%s=%llu\n", op::RejectReasonName(static_cast<op::RejectReason>(r)), n);
  }
  for (std::size_t r = 1; r < s.results.size(); ++r) {
    std::fprintf(out, "operator_%s=%llu\n", op::CommandResultName(static_cast<op::CommandResult>(r)),
                 static_cast<unsigned long long>(s.results[r]));
  }
  std::fprintf(out,
               "operator_over_budget_cycles=%llu\noperator_heartbeat_stops=%llu\noperator_heartbeat_stop_cycle=%llu\n"
               "operator_estop_cycle=%llu\noperator_status_sent=%llu\n",
               static_cast<unsigned long long>(s.over_budget_cycles), static_cast<unsigned long long>(s.heartbeat_stops),
               static_cast<unsigned long long>(s.heartbeat_stop_cycle), static_cast<unsigned long long>(s.estop_cycle),
               static_cast<unsigned long long>(s.status_sent));
}

}  // namespace fw::app
