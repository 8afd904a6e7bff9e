// can_bus.h: the batch CAN bus interface every back end implements (socketcan, sim).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/can_frame.h"
#include "hal/status.h"

namespace fw::hal {

// Outcome of a batch call: the status and how many frames were moved.
struct IoResult {
  Status status = Status::kOk;
  std::size_t count = 0;
};

// Error state of a CAN controller (ISO 11898-1 fault confinement).
enum class BusState : std::uint8_t { kErrorActive = 0, kErrorWarning, kErrorPassive, kBusOff };

// Running totals since the bus was opened. Back ends fill what they can observe.
struct BusCounters {
  std::uint64_t tx_frames = 0;     // frames accepted by Send
  std::uint64_t rx_frames = 0;     // frames returned by Receive
  std::uint64_t tx_refused = 0;    // frames Send could not queue (queue full) -> kWouldBlock
  std::uint64_t rx_overflow = 0;   // frames lost because the receive queue was full
  std::uint64_t error_frames = 0;  // error frames / controller error reports seen
  std::uint64_t bus_off_events = 0;
  BusState state = BusState::kErrorActive;
};

// One CAN bus as seen from one node. Non-blocking and batch-oriented so a 1 kHz loop does one
// call per direction per bus per tick.
//
// Send(frames): queues frames in order until the first one that does not fit or is invalid.
//   Returns {kOk, n} when all n were queued; {kWouldBlock, k} when the queue filled after k;
//   {kInvalidInput, k} when frame k fails IsValidFrame (frames before it were queued);
//   {kBusOff, 0} / {kUnavailable, 0} when the bus cannot send at all.
// Receive(out): moves up to out.size() received frames, oldest first, into out[0..count).
//   Returns {kOk, count} (count may be 0: nothing pending); {kOverflow, count} when frames were
//   lost since the last call (count is still valid; see BusCounters::rx_overflow);
//   {kBusOff, count} / {kUnavailable, 0} on controller trouble.
// Counters(): a copy of the running totals and the controller state.
//
// Implementations are not thread-safe; one owner calls them from one thread. The destructor
// is protected and non-virtual: buses are never deleted through this interface (DESIGN.md s4).
class CanBus {
 public:
  virtual IoResult Send(std::span<const CanFrame> frames) = 0;
  virtual IoResult Receive(std::span<CanFrame> out) = 0;
  virtual BusCounters Counters() const = 0;

 protected:
  CanBus() = default;
  CanBus(const CanBus&) = default;
  CanBus& operator=(const CanBus&) = default;
  ~CanBus() = default;
};

}  // namespace fw::hal
