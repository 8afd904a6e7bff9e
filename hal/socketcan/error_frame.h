// error_frame.h: interpretation of SocketCAN error frames (linux/can/error.h) and the bus state
// they imply.
#pragma once

#include <linux/can.h>

#include <cstdint>

#include "hal/can_bus.h"

namespace fw::hal::socketcan {

// What one error frame reports. Classes come from the CAN_ERR_* bits of the identifier;
// controller details from data[1], error counters from data[6..7] (when CAN_ERR_CNT is set or
// the driver fills them anyway).
struct ErrorReport {
  bool tx_timeout = false;
  bool lost_arbitration = false;
  bool controller = false;
  bool protocol = false;
  bool transceiver = false;
  bool no_ack = false;
  bool bus_off = false;
  bool bus_error = false;
  bool restarted = false;
  // Controller problem details (data[1]), meaningful when `controller`.
  bool rx_overflow = false;  // the controller's own receive buffer overflowed
  bool tx_overflow = false;
  bool warning = false;      // rx or tx error counter reached 96
  bool passive = false;      // rx or tx error counter reached 128
  bool back_to_active = false;
  std::uint8_t tx_error_count = 0;
  std::uint8_t rx_error_count = 0;
};

// Decodes an error frame (the caller checked CAN_ERR_FLAG).
ErrorReport DecodeErrorFrame(const canfd_frame& wire);

// Controller state after a report, following ISO 11898-1 fault confinement: bus-off wins;
// a restart or a return to error-active clears everything; while bus-off, nothing but those
// two leaves it; otherwise the reported level (passive, else warning) is the new state, in
// either direction, as the kernel's can_change_state() reports decreases too.
BusState NextBusState(BusState current, const ErrorReport& report);

// Running totals of error frames by class (one frame may count in several).
struct ErrorCounts {
  std::uint64_t bus_off = 0;
  std::uint64_t restarted = 0;
  std::uint64_t warning = 0;
  std::uint64_t passive = 0;
  std::uint64_t back_to_active = 0;
  std::uint64_t no_ack = 0;
  std::uint64_t protocol = 0;
  std::uint64_t lost_arbitration = 0;
  std::uint64_t transceiver = 0;
  std::uint64_t tx_timeout = 0;
  std::uint64_t bus_error = 0;
  std::uint64_t controller_rx_overflow = 0;
  std::uint64_t controller_tx_overflow = 0;
};
void AccumulateErrorCounts(const ErrorReport& report, ErrorCounts* counts);

// The error classes the back end subscribes to by default: all of them (CAN_ERR_MASK).
inline constexpr std::uint32_t kAllErrorClasses = CAN_ERR_MASK;

}  // namespace fw::hal::socketcan
