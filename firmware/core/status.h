// status.h: the error vocabulary of the firmware; every fallible function returns a Status.
#pragma once

#include <cstdint>

namespace fw {

// Status codes, never exceptions. Each function documents which codes it returns and what its
// outputs hold when the status is not kOk.
enum class Status : std::uint8_t {
  kOk = 0,
  kInvalidInput,         // NaN/Inf or out-of-domain argument
  kInfeasible,           // an optimisation problem has no feasible point
  kIterationLimit,       // an iterative method hit its cap before converging
  kNotPositiveDefinite,  // a matrix that must be positive definite is not
  kNumericalFailure,     // a factorisation or step broke down numerically
  kCapacityExceeded,     // a fixed-capacity container or buffer is full
  kOutOfRange,           // an index or value lies outside its allowed range
  kNotFound,             // a named item does not exist
  kParseError,           // malformed text or frame
  kTimeout,              // a deadline passed before the data arrived
  kStale,                // data exists but is older than allowed
  kBusOff,               // a CAN controller is in bus-off
  kUnavailable,          // a device or interface is closed or vanished
  kWouldBlock,           // the operation would block (full queue); retry later
  kNotReady,             // called before the required initialisation
};

// Human-readable name of a status ("ok", "infeasible", ...); never returns null.
const char* StatusName(Status status);

inline bool Ok(Status status) { return status == Status::kOk; }

}  // namespace fw
