// operator_options.cc: CLI11 definitions of the simulation's operator channel options.
#include "sim_host/operator_options.h"

#include <CLI/CLI.hpp>

namespace fw::sim {

void AddOperatorOptions(CLI::App* app, OperatorOptions* o) {
  const char* group = "operator channel (fw-teleop; firmware/operator/README.md)";
  app->add_option("--operator-port", o->port, "take operator commands on UDP 127.0.0.1:PORT (the walk scenario then gives no command of its own)")
      ->check(CLI::Range(1, 65535))
      ->group(group);
  app->add_option("--operator-peer-port", o->peer_port, "fw-teleop's UDP port on 127.0.0.1 (default PORT + 1)")
      ->check(CLI::Range(1, 65535))
      ->group(group);
  app->add_option("--operator-key", o->key_file, "pre-shared key file (hex, chmod 600)")->group(group);
  app->add_option("--operator-heartbeat-ms", o->heartbeat_ms, "heartbeat timeout, ms of controller time (default 200)")
      ->check(CLI::Range(10.0, 10000.0))
      ->group(group);
}

bool ApplyOperatorOptions(const OperatorOptions& o, app::OperatorLinkConfig* c, std::string* error) {
  if (o.port == 0) {
    if (o.peer_port != 0 || !o.key_file.empty() || o.heartbeat_ms != 0) {
      *error = "--operator-peer-port, --operator-key and --operator-heartbeat-ms need --operator-port";
      return false;
    }
    return true;
  }
  if (o.key_file.empty()) {
    *error = "--operator-port needs --operator-key FILE";
    return false;
  }
  if (o.key_file.size() >= c->key_file.size()) {
    *error = "--operator-key: the path is longer than " + std::to_string(c->key_file.size() - 1) + " characters";
    return false;
  }
  const int peer = o.peer_port != 0 ? o.peer_port : o.port + 1;
  if (peer > 65535 || peer == o.port) {
    *error = "--operator-peer-port: must differ from --operator-port and lie in 1..65535";
    return false;
  }
  c->enabled = true;
  c->bind = hal::udp::UdpEndpoint{0x7f000001u, static_cast<std::uint16_t>(o.port)};
  c->peer = hal::udp::UdpEndpoint{0x7f000001u, static_cast<std::uint16_t>(peer)};
  c->key_file = {};
  for (std::size_t i = 0; i < o.key_file.size(); ++i) c->key_file[i] = o.key_file[i];
  if (o.heartbeat_ms != 0) c->heartbeat_ms = o.heartbeat_ms;
  return true;
}

}  // namespace fw::sim
