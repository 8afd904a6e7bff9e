// hal_status.cc: names for the HalStatus codes.
#include "hal/hal_status.h"

namespace fw::hal {

const char* HalStatusName(HalStatus status) {
  switch (status) {
    case HalStatus::kOk: return "ok";
    case HalStatus::kInvalidArgument: return "invalid_argument";
    case HalStatus::kWouldBlock: return "would_block";
    case HalStatus::kOverflow: return "overflow";
    case HalStatus::kBusOff: return "bus_off";
    case HalStatus::kUnavailable: return "unavailable";
    case HalStatus::kParseError: return "parse_error";
    case HalStatus::kNotFound: return "not_found";
    case HalStatus::kStale: return "stale";
    case HalStatus::kCapacityExceeded: return "capacity_exceeded";
    case HalStatus::kNotReady: return "not_ready";
  }
  return "unknown_hal_status";
}

}  // namespace fw::hal
