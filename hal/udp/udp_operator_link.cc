// udp_operator_link.cc: the UDP operator link (socket, bind, recvfrom/sendto with MSG_DONTWAIT).
#include "hal/udp/udp_operator_link.h"

#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

namespace fw::hal::udp {
namespace {

sockaddr_in ToSockaddr(const UdpEndpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(e.port);
  a.sin_addr.s_addr = htonl(e.addr);
  return a;
}

}  // namespace

Status ParseUdpEndpoint(std::string_view text, UdpEndpoint* out) {
  // Four decimal octets separated by dots, a colon, a decimal port; no blanks, no signs.
  std::uint32_t addr = 0;
  std::size_t i = 0;
  for (int octet = 0; octet < 4; ++octet) {
    std::uint32_t v = 0;
    std::size_t digits = 0;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9' && digits < 4) {
      v = v * 10 + static_cast<std::uint32_t>(text[i] - '0');
      ++i;
      ++digits;
    }
    if (digits == 0 || digits > 3 || v > 255) return Status::kParseError;
    addr = (addr << 8) | v;
    const char sep = octet < 3 ? '.' : ':';
    if (i >= text.size() || text[i] != sep) return Status::kParseError;
    ++i;
  }
  std::uint32_t port = 0;
  std::size_t digits = 0;
  for (; i < text.size(); ++i, ++digits) {
    if (text[i] < '0' || text[i] > '9' || digits >= 5) return Status::kParseError;
    port = port * 10 + static_cast<std::uint32_t>(text[i] - '0');
  }
  if (digits == 0 || port == 0 || port > 65535) return Status::kParseError;
  out->addr = addr;
  out->port = static_cast<std::uint16_t>(port);
  return Status::kOk;
}

Status UdpOperatorLink::Open(const UdpEndpoint& bind_to, const UdpEndpoint& peer, int* error) {
  Close();
  counters_ = OperatorLinkCounters{};
  last_error_ = 0;
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    if (error != nullptr) *error = errno;
    return Status::kUnavailable;
  }
  const sockaddr_in a = ToSockaddr(bind_to);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    if (error != nullptr) *error = errno;
    ::close(fd);
    return Status::kUnavailable;
  }
  fd_ = fd;
  peer_ = peer;
  return Status::kOk;
}

void UdpOperatorLink::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::uint16_t UdpOperatorLink::local_port() const {
  if (fd_ < 0) return 0;
  sockaddr_in a{};
  socklen_t len = sizeof a;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) return 0;
  return ntohs(a.sin_port);
}

Status UdpOperatorLink::Receive(std::uint8_t* buf, std::size_t cap, std::size_t* n) {
  if (fd_ < 0) return Status::kUnavailable;
  for (int k = 0; k < kMaxSkipsPerReceive; ++k) {
    sockaddr_in from{};
    socklen_t len = sizeof from;
    // MSG_TRUNC: the return value is the datagram's full length even when cap is smaller.
    const ssize_t got = ::recvfrom(fd_, buf, cap, MSG_DONTWAIT | MSG_TRUNC, reinterpret_cast<sockaddr*>(&from), &len);
    if (got < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return Status::kWouldBlock;
      if (errno == EINTR) continue;
      last_error_ = errno;
      ++counters_.errors;  // e.g. ECONNREFUSED reported for an earlier send: keep going
      continue;
    }
    if (from.sin_family != AF_INET || ntohl(from.sin_addr.s_addr) != peer_.addr || ntohs(from.sin_port) != peer_.port) {
      ++counters_.wrong_peer;
      continue;
    }
    ++counters_.rx_datagrams;
    *n = static_cast<std::size_t>(got);
    if (static_cast<std::size_t>(got) > cap) {
      ++counters_.oversized;
      return Status::kCapacityExceeded;
    }
    return Status::kOk;
  }
  return Status::kWouldBlock;
}

Status UdpOperatorLink::Send(const std::uint8_t* data, std::size_t n) {
  if (fd_ < 0) return Status::kUnavailable;
  if (data == nullptr || n == 0) return Status::kInvalidInput;
  const sockaddr_in to = ToSockaddr(peer_);
  const ssize_t sent = ::sendto(fd_, data, n, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  if (sent == static_cast<ssize_t>(n)) {
    ++counters_.tx_datagrams;
    return Status::kOk;
  }
  if (sent < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
    ++counters_.tx_refused;
    return Status::kWouldBlock;
  }
  last_error_ = sent < 0 ? errno : EMSGSIZE;
  ++counters_.errors;
  return Status::kUnavailable;
}

}  // namespace fw::hal::udp
