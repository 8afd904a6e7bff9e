// operator_config.h: the fw-robot configuration's operator channel line (robot_config.h parses
// it): UDP endpoints, key file, heartbeat timeout and status rate.
//
//   operator bind=127.0.0.1:47100 peer=127.0.0.1:47101 key_file=/etc/fw/operator.key heartbeat_ms=200 status_hz=50
//
// key_file is required; the others default to the values below (loopback: an operator on the
// onboard computer itself or tunnelled to it). Without an operator line fw-robot takes no
// operator commands (the robot stands).
#pragma once

#include <array>
#include <cstdint>

#include "hal/udp/udp_operator_link.h"

namespace fw::app {

inline constexpr std::size_t kKeyFilePathCapacity = 256;

struct OperatorLinkConfig {
  bool enabled = false;  // an operator line was given
  hal::udp::UdpEndpoint bind{0x7f000001u, 47100};
  hal::udp::UdpEndpoint peer{0x7f000001u, 47101};
  std::array<char, kKeyFilePathCapacity> key_file{};
  double heartbeat_ms = 200.0;  // 10 .. 10000
  double status_hz = 50.0;      // 0 (no status) .. 1000
};

// Control cycles of the heartbeat timeout and of the status period at rate_hz (each >= 1;
// status 0 when status_hz is 0).
std::uint32_t HeartbeatTimeoutCycles(const OperatorLinkConfig& c, double rate_hz);
std::uint32_t StatusPeriodCycles(const OperatorLinkConfig& c, double rate_hz);

}  // namespace fw::app
