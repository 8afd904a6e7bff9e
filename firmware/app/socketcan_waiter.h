// socketcan_waiter.h: the free-running loop's wait for bus activity over SocketCAN (ppoll).
#pragma once

#include <array>
#include <cstddef>

#include "firmware/app/robot_runtime.h"
#include "hal/socketcan/bus_waiter.h"
#include "hal/socketcan/socketcan_bus.h"

namespace fw::app {

class SocketCanWaiter final : public ActivityWaiter {
 public:
  void Add(const hal::socketcan::SocketCanBus* bus) {
    if (count_ < buses_.size()) buses_[count_++] = bus;
  }
  // Buses are added in configuration order, so bit b of the mask is config bus b.
  std::uint32_t WaitActivity(hal::TimeNs deadline_ns) override {
    std::uint32_t mask = 0;
    if (hal::socketcan::WaitReadable(std::span<const hal::socketcan::SocketCanBus* const>(buses_.data(), count_),
                                     deadline_ns, &mask) != Status::kOk) {
      return ~0u;
    }
    return mask;
  }

 private:
  std::array<const hal::socketcan::SocketCanBus*, hal::kMaxBuses> buses_{};
  std::size_t count_ = 0;
};

}  // namespace fw::app
