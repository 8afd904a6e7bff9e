// bus_waiter.cc: waits until any of several SocketCAN buses has a frame pending, or a deadline.
#include "hal/socketcan/bus_waiter.h"

#include <errno.h>

#include <array>

namespace fw::hal::socketcan {

TimeNs MonotonicNowNs(const SocketApi& api) {
  timespec ts{};
  api.clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * kNsPerS + static_cast<TimeNs>(ts.tv_nsec);
}

Status WaitReadable(std::span<const SocketCanBus* const> buses, TimeNs deadline_ns,
                       std::uint32_t* ready_mask, const SocketApi& api) {
  constexpr std::size_t kMaxWait = 32;
  if (ready_mask == nullptr || buses.size() > kMaxWait) return Status::kInvalidInput;
  *ready_mask = 0;
  std::array<pollfd, kMaxWait> fds{};
  std::array<std::uint8_t, kMaxWait> owner{};
  nfds_t count = 0;
  for (std::size_t i = 0; i < buses.size(); ++i) {
    if (buses[i] == nullptr) return Status::kInvalidInput;
    if (buses[i]->socket_fd() < 0) continue;
    fds[count].fd = buses[i]->socket_fd();
    fds[count].events = POLLIN;
    owner[count] = static_cast<std::uint8_t>(i);
    ++count;
  }
  for (int attempt = 0; attempt < 8; ++attempt) {
    TimeNs left_ns = deadline_ns - MonotonicNowNs(api);
    if (left_ns < 0) left_ns = 0;
    const timespec timeout{static_cast<time_t>(left_ns / kNsPerS), static_cast<long>(left_ns % kNsPerS)};
    const int r = api.ppoll(fds.data(), count, &timeout, nullptr);
    if (r < 0) {
      if (errno == EINTR) continue;
      return Status::kUnavailable;
    }
    for (nfds_t k = 0; k < count; ++k) {
      if ((fds[k].revents & (POLLIN | POLLERR | POLLHUP)) != 0) *ready_mask |= 1u << owner[k];
    }
    return Status::kOk;
  }
  return Status::kOk;  // interrupted throughout: report a timeout, the caller re-checks time
}

}  // namespace fw::hal::socketcan
