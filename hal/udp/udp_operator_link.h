// udp_operator_link.h: the operator link over UDP/IPv4 (Linux sockets, non-blocking): bound to
// a local address and port, talking to one configured peer address and port; datagrams from any
// other sender are dropped and counted (wrong_peer). Used by fw-robot and the simulation; the
// host tool fw-teleop is its peer.
//
//   UdpEndpoint bind, peer;  ParseUdpEndpoint("127.0.0.1:47100", &bind);  ...
//   UdpOperatorLink link;  int err = 0;
//   if (link.Open(bind, peer, &err) != Status::kOk) report strerror(err);
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "hal/operator_link.h"
#include "hal/status.h"

namespace fw::hal::udp {

struct UdpEndpoint {
  std::uint32_t addr = 0;  // IPv4, host byte order (127.0.0.1 = 0x7f000001)
  std::uint16_t port = 0;
};

// "A.B.C.D:PORT" (dotted quad, port 1..65535). kOk, or kParseError (*out unchanged).
Status ParseUdpEndpoint(std::string_view text, UdpEndpoint* out);

class UdpOperatorLink final : public OperatorLink {
 public:
  // Datagrams from other senders skipped per Receive call at most (then kWouldBlock): with the
  // channel's 8 calls per cycle, at most 40 recvfrom calls per cycle under a foreign flood.
  static constexpr int kMaxSkipsPerReceive = 4;

  UdpOperatorLink() = default;
  UdpOperatorLink(const UdpOperatorLink&) = delete;
  UdpOperatorLink& operator=(const UdpOperatorLink&) = delete;
  ~UdpOperatorLink() { Close(); }

  // Opens a non-blocking datagram socket bound to `bind` (port 0: any). kOk, or kUnavailable with
  // *error the errno of the failing call (socket, bind). Closes a previous socket first.
  Status Open(const UdpEndpoint& bind, const UdpEndpoint& peer, int* error);
  void Close();
  bool open() const { return fd_ >= 0; }
  // The bound port (after Open with port 0), 0 when closed.
  std::uint16_t local_port() const;

  Status Receive(std::uint8_t* buf, std::size_t cap, std::size_t* n) override;
  Status Send(const std::uint8_t* data, std::size_t n) override;
  OperatorLinkCounters Counters() const override { return counters_; }
  // errno of the last failed receive or send (0: none).
  int last_error() const { return last_error_; }

 private:
  int fd_ = -1;
  UdpEndpoint peer_;
  OperatorLinkCounters counters_;
  int last_error_ = 0;
};

}  // namespace fw::hal::udp
