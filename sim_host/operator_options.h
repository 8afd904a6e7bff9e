// operator_options.h: the simulation's operator channel options (--operator-port, ...): the same
// UDP channel as fw-robot's `operator` configuration line, so that fw-teleop drives the
// simulated robot as it drives the real one. They override an operator line of --config.
#pragma once

#include <string>

#include "firmware/app/operator_config.h"

namespace CLI {
class App;
}

namespace fw::sim {

struct OperatorOptions {
  int port = 0;             // --operator-port: bind 127.0.0.1:PORT (0: no channel unless --config has one)
  int peer_port = 0;        // --operator-peer-port: fw-teleop's port (0: PORT + 1)
  std::string key_file;     // --operator-key (required with --operator-port)
  double heartbeat_ms = 0;  // --operator-heartbeat-ms (0: the configuration's, default 200)
};

void AddOperatorOptions(CLI::App* app, OperatorOptions* o);

// Applies the options to the configuration's operator line. false with *error naming the
// option when --operator-port is given without --operator-key (or the path is too long).
bool ApplyOperatorOptions(const OperatorOptions& o, app::OperatorLinkConfig* c, std::string* error);

}  // namespace fw::sim
