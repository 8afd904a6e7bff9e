// hal_status.h: result codes of HAL and driver calls (hal/ may not include firmware/core/status.h).
#pragma once

#include <cstddef>
#include <cstdint>

namespace fw::hal {

// Status of a HAL or driver operation. hal/ and drivers/ sit below the firmware core in the
// dependency arrows (DESIGN.md section 3), so they carry their own small code set; the
// composition root maps it onto fw::Status where it needs to. New codes go at the end.
enum class HalStatus : std::uint8_t {
  kOk = 0,
  kInvalidArgument,   // a malformed frame, length, id, index or NaN input
  kWouldBlock,        // a queue is full (send) or the operation would block; retry later
  kOverflow,          // frames were lost because a receive queue was full (see counters)
  kBusOff,            // the CAN controller is bus-off
  kUnavailable,       // the interface is closed, missing or not configured
  kParseError,        // a received frame does not decode (wrong length, bad field)
  kNotFound,          // no device with that bus/id in the wiring
  kStale,             // a device did not answer in this cycle
  kCapacityExceeded,  // a fixed-capacity table is full
  kNotReady,          // called before Init/Configure succeeded
};

// Short lower-case name ("ok", "would_block", ...); never null.
const char* HalStatusName(HalStatus status);

inline constexpr bool HalOk(HalStatus status) { return status == HalStatus::kOk; }

// Outcome of a batch call: the status and how many frames were moved.
struct IoResult {
  HalStatus status = HalStatus::kOk;
  std::size_t count = 0;
};

}  // namespace fw::hal
