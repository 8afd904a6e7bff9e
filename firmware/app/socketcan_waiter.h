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
  void WaitActivity(hal::TimeNs deadline_ns) override {
    std::uint32_t mask = 0;
    hal::socketcan::WaitReadable(std::span<const hal::socketcan::SocketCanBus* const>(buses_.data(), count_),
                                 deadline_ns, &mask);
  }

 private:
  std::array<const hal::socketcan::SocketCanBus*, hal::kMaxBuses> buses_{};
  std::size_t count_ = 0;
};

}  // namespace fw::app
