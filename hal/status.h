// status.h: the one status vocabulary of firmware, HAL and drivers; every fallible function
// returns a Status (never an exception).
//
// It lives in hal/ because hal/ is the bottom of the dependency arrows (DESIGN.md section 3):
// drivers/ and the firmware core include it from here. The values are pinned: they are written
// into tick recordings (firmware/app/tick_record.h) and reports, so a code keeps its number for
// ever and new codes go at the end. The enum is [[nodiscard]]: a dropped status does not compile;
// a call whose status is deliberately ignored says so with `IgnoreStatus(call, "reason")`.
#pragma once

#include <cstdint>

namespace fw {

// Each function documents which codes it returns and what its outputs hold when the status is
// not kOk.
enum class [[nodiscard]] Status : std::uint8_t {
  kOk = 0,
  kInvalidInput = 1,         // NaN/Inf, out-of-domain argument, malformed frame length/id/index
  kInfeasible = 2,           // an optimisation problem has no feasible point
  kIterationLimit = 3,       // an iterative method hit its cap before converging
  kNotPositiveDefinite = 4,  // a matrix that must be positive definite is not
  kNumericalFailure = 5,     // a factorisation or step broke down numerically
  kCapacityExceeded = 6,     // a fixed-capacity container, table or buffer is full
  kOutOfRange = 7,           // an index or value lies outside its allowed range
  kNotFound = 8,             // a named item (device, joint, file entry) does not exist
  kParseError = 9,           // malformed text, or a received frame that does not decode
  kTimeout = 10,             // a deadline passed before the data arrived
  kStale = 11,               // data exists but is older than allowed (a device did not answer)
  kBusOff = 12,              // a CAN controller is in bus-off
  kUnavailable = 13,         // a device or interface is closed, missing or vanished
  kWouldBlock = 14,          // the operation would block (full queue); retry later
  kNotReady = 15,            // called before the required initialisation
  kOverflow = 16,            // data was lost because a receive queue was full (see counters)
};
inline constexpr int kNumStatusCodes = 17;

// Short lower-case name ("ok", "would_block", ...); never null ("unknown_status" for a value
// that is not a code, e.g. a corrupt byte read from a file).
const char* StatusName(Status status);

constexpr bool Ok(Status status) { return status == Status::kOk; }

// Drops a status on purpose; `reason` documents why at the call site (it is not used).
constexpr void IgnoreStatus(Status /*status*/, const char* /*reason*/) {}

// Keeps the first failure of a sequence of calls: `Status s = Status::kOk; KeepFirstError(&s, A());
// KeepFirstError(&s, B());` leaves s at A's code if A failed, else at B's.
constexpr void KeepFirstError(Status* first, Status status) {
  if (*first == Status::kOk) *first = status;
}

}  // namespace fw
