// status.cc: names of the Status codes.
#include "hal/status.h"

namespace fw {

const char* StatusName(Status status) {
  switch (status) {
    case Status::kOk: return "ok";
    case Status::kInvalidInput: return "invalid_input";
    case Status::kInfeasible: return "infeasible";
    case Status::kIterationLimit: return "iteration_limit";
    case Status::kNotPositiveDefinite: return "not_positive_definite";
    case Status::kNumericalFailure: return "numerical_failure";
    case Status::kCapacityExceeded: return "capacity_exceeded";
    case Status::kOutOfRange: return "out_of_range";
    case Status::kNotFound: return "not_found";
    case Status::kParseError: return "parse_error";
    case Status::kTimeout: return "timeout";
    case Status::kStale: return "stale";
    case Status::kBusOff: return "bus_off";
    case Status::kUnavailable: return "unavailable";
    case Status::kWouldBlock: return "would_block";
    case Status::kNotReady: return "not_ready";
    case Status::kOverflow: return "overflow";
  }
  return "unknown_status";
}

}  // namespace fw
