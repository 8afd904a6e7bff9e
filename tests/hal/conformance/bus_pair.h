// bus_pair.h: two nodes on one CAN bus of some back end, as the bus conformance suite sees them.
#pragma once

#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "hal/can_bus.h"
#include "hal/time.h"

namespace fw::conformance {

// One back end under test: two CanBus endpoints on the same bus (a frame sent by one is
// received by the other, never by itself) and the means to make the bus misbehave.
class BusPair {
 public:
  virtual ~BusPair() = default;
  virtual hal::CanBus& a() = 0;
  virtual hal::CanBus& b() = 0;
  // Whether the bus carries CAN FD frames.
  virtual bool supports_fd() const = 0;
  // The clock receive timestamps are taken on, ns.
  virtual hal::TimeNs Now() = 0;
  // Returns once frames sent before the call can be received at `rx` (a kernel may deliver
  // them a moment later), or after a bound of at most 0.5 s.
  virtual void Settle(hal::CanBus& rx) = 0;
  // The bus controller goes bus-off / recovers (restart reported), for every node on the bus.
  virtual void InjectBusOff() = 0;
  virtual void InjectRecovery() = 0;
  // False when the pair runs on a test double that allocates (the in-memory fake kernel).
  virtual bool allocation_free() const { return true; }
};

struct BackendSpec {
  std::string name;
  std::function<std::unique_ptr<BusPair>()> make;
};

// The back ends this process tests: the in-memory sim bus and SocketCAN over the fake kernel
// always; SocketCAN over a real (virtual) interface when the environment names one:
//   FW_CONFORMANCE_VCAN=vcan0          an FD-capable interface (MTU 72)
//   FW_CONFORMANCE_VCAN_CLASSIC=vcan1  a classic-only interface (MTU 16)
std::vector<BackendSpec> AllBackends();

// GoogleTest prints a parameter with this (the name instead of the object's bytes).
inline void PrintTo(const BackendSpec& spec, std::ostream* os) { *os << spec.name; }

}  // namespace fw::conformance
