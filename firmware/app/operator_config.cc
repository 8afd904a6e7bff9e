// operator_config.cc: control-cycle counts of the operator line's times.
#include "firmware/app/operator_config.h"

namespace fw::app {

std::uint32_t HeartbeatTimeoutCycles(const OperatorLinkConfig& c, double rate_hz) {
  const double cycles = c.heartbeat_ms * 1e-3 * rate_hz;
  return cycles < 1.0 ? 1u : static_cast<std::uint32_t>(cycles + 0.5);
}

std::uint32_t StatusPeriodCycles(const OperatorLinkConfig& c, double rate_hz) {
  if (c.status_hz <= 0.0) return 0;
  const double cycles = rate_hz / c.status_hz;
  return cycles < 1.0 ? 1u : static_cast<std::uint32_t>(cycles + 0.5);
}

}  // namespace fw::app
