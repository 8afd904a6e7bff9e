// operator_setup.h: builds the operator channel from the configuration's operator line: reads the
// key file, opens the UDP link, configures the channel over the controller. fw-robot and the
// simulation use it, then install &stack->channel with RobotRuntime::set_operator.
#pragma once

#include <cstddef>
#include <cstdio>

#include "firmware/app/operator_config.h"
#include "firmware/controller/controller.h"
#include "firmware/operator/controller_target.h"
#include "firmware/operator/operator_channel.h"
#include "hal/udp/udp_operator_link.h"

namespace fw::app {

struct OperatorStack {
  explicit OperatorStack(controller::Controller* controller) : target(controller) {}
  hal::udp::UdpOperatorLink link;
  op::ControllerTarget target;
  op::OperatorChannel channel;
};

// kOk; the key file's statuses (kNotFound, kInvalidInput, kParseError: a configuration error);
// kUnavailable when the socket cannot be opened or bound. error: one line naming the cause.
Status SetUpOperatorChannel(const OperatorLinkConfig& config, double rate_hz, OperatorStack* stack, char* error,
                            std::size_t error_cap);

// One `key=value` line per figure of the channel (operator_datagrams=..., operator_rejected_bad_mac=...).
void WriteOperatorReport(std::FILE* out, const op::OperatorChannel& channel, const hal::OperatorLinkCounters& link);

}  // namespace fw::app
