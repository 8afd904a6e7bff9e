// sim_can_network.h: the in-memory multi-bus CAN back end: a controller port and a device port
// per bus, fixed-capacity queues, worst-case bus-time accounting and fault injection.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/can_bus.h"
#include "hal/can_timing.h"
#include "hal/clock.h"
#include "hal/sim/frame_queue.h"

namespace fw::hal::sim {

// Frames one receiver can hold (per bus and direction). One 1 kHz tick of the default wiring
// puts at most 9 frames in a direction; 256 leaves room for many missed Receive calls.
inline constexpr std::size_t kSimQueueCapacity = 256;

// The two ends of a simulated bus: the controller (drivers/ on the robot computer) and the
// devices (simulated actuators and sensors, all sharing one port).
enum class Side : std::uint8_t { kController = 0, kDevices = 1 };

class SimCanNetwork;

// One node's view of one simulated bus; implements the HAL CanBus contract (can_bus.h).
// Send never blocks: a frame goes straight into the other side's receive queue, and when that
// queue is full the frame is lost and counted as rx_overflow on the receiving port (as a real
// controller's receive FIFO would). Frames are stamped with the network clock's time.
class SimCanPort final : public CanBus {
 public:
  IoResult Send(std::span<const CanFrame> frames) override;
  IoResult Receive(std::span<CanFrame> out) override;
  BusCounters Counters() const override { return counters_; }
  // Ports are created and wired only by SimCanNetwork; a default-constructed port is unusable.
  SimCanPort() = default;

 private:
  friend class SimCanNetwork;
  SimCanNetwork* network_ = nullptr;
  BusId bus_ = 0;
  Side side_ = Side::kController;
  BusCounters counters_;
  bool overflow_pending_ = false;  // frames were lost since the last Receive
  FrameQueue<kSimQueueCapacity> rx_;
};

// About 330 KB (kMaxBuses x 2 ports x kSimQueueCapacity frames): allocate it statically or on
// the heap, not on a small stack.
class SimCanNetwork {
 public:
  // A network of num_buses buses (1..kMaxBuses); clock (may be null: timestamps stay 0) is
  // read at every Send. Bit rates default to 1 Mbit/s classic until SetBitRates.
  SimCanNetwork(std::size_t num_buses, const Clock* clock);
  SimCanNetwork(const SimCanNetwork&) = delete;
  SimCanNetwork& operator=(const SimCanNetwork&) = delete;

  std::size_t num_buses() const { return num_buses_; }
  // The port of `side` on `bus`; nullptr when bus >= num_buses().
  SimCanPort* Port(BusId bus, Side side);
  // Rates used for bus-time accounting. kInvalidInput for an unknown bus or a zero rate.
  Status SetBitRates(BusId bus, const BusBitRates& rates);

  // Worst-case time the bus was busy with frames sent since construction or ResetLoad(), ns
  // (hal/can_timing.h); divide by elapsed time for the load. 0 for an unknown bus.
  TimeNs busy_ns(BusId bus) const;
  void ResetLoad();

  // Fault injection. Bus off: both ports' Send/Receive return kBusOff and move nothing, and
  // frames in flight are dropped; clearing it returns the bus to error-active.
  Status SetBusOff(BusId bus, bool off);
  // Drops the next `count` frames with identifier `can_id` sent from `from` on `bus`
  // (count 0 clears the rule). One rule per bus and side.
  Status DropNext(BusId bus, Side from, std::uint32_t can_id, std::uint32_t count);

 private:
  friend class SimCanPort;
  struct DropRule {
    std::uint32_t can_id = 0;
    std::uint32_t remaining = 0;
  };
  struct Bus {
    std::array<SimCanPort, 2> ports;  // indexed by Side
    BusBitRates rates;
    TimeNs busy_ns = 0;
    bool bus_off = false;
    std::array<DropRule, 2> drop;     // indexed by the sending Side
  };
  // Delivers one valid frame sent from `from` on `bus`.
  void Deliver(Bus& bus, Side from, const CanFrame& frame);

  std::size_t num_buses_ = 0;
  const Clock* clock_ = nullptr;
  std::array<Bus, kMaxBuses> buses_;
};

}  // namespace fw::hal::sim
