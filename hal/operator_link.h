// operator_link.h: the operator channel's transport as the firmware sees it: whole datagrams in
// and out, polled without blocking (UDP on the robot and in the simulation: hal/udp/).
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/status.h"

namespace fw::hal {

struct OperatorLinkCounters {
  std::uint64_t rx_datagrams = 0;  // returned by Receive (any content)
  std::uint64_t tx_datagrams = 0;  // accepted by Send
  std::uint64_t tx_refused = 0;    // Send returned kWouldBlock (socket buffer full)
  std::uint64_t wrong_peer = 0;    // dropped: not from the configured operator address and port
  std::uint64_t oversized = 0;     // returned as kCapacityExceeded: longer than the caller's buffer
  std::uint64_t errors = 0;        // other receive/send failures
};

// Receive(buf, cap, n): takes the next datagram from the configured peer.
//   kOk: *n bytes in buf[0..*n). kWouldBlock: nothing waiting (at once, never sleeps).
//   kCapacityExceeded: the datagram was longer than cap; it is dropped, *n = its length.
//   kUnavailable: the link is not open.
//   Datagrams from other senders are dropped inside (counted as wrong_peer), so a bounded number
//   of them is skipped per call; after that the call returns kWouldBlock.
// Send(data, n): one datagram to the peer. kOk, kWouldBlock (buffer full; dropped),
//   kUnavailable (not open), kInvalidInput (null data or n == 0).
class OperatorLink {
 public:
  virtual Status Receive(std::uint8_t* buf, std::size_t cap, std::size_t* n) = 0;
  virtual Status Send(const std::uint8_t* data, std::size_t n) = 0;
  virtual OperatorLinkCounters Counters() const = 0;

 protected:
  OperatorLink() = default;
  OperatorLink(const OperatorLink&) = default;
  OperatorLink& operator=(const OperatorLink&) = default;
  ~OperatorLink() = default;
};

}  // namespace fw::hal
