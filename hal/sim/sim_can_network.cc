// sim_can_network.cc: the in-memory multi-bus CAN back end.
#include "hal/sim/sim_can_network.h"

namespace fw::hal::sim {

SimCanNetwork::SimCanNetwork(std::size_t num_buses, const Clock* clock)
    : num_buses_(num_buses == 0 ? 1 : (num_buses > kMaxBuses ? kMaxBuses : num_buses)),
      clock_(clock) {
  for (std::size_t b = 0; b < kMaxBuses; ++b) {
    for (std::size_t s = 0; s < 2; ++s) {
      SimCanPort& port = buses_[b].ports[s];
      port.network_ = this;
      port.bus_ = static_cast<BusId>(b);
      port.side_ = static_cast<Side>(s);
    }
  }
}

SimCanPort* SimCanNetwork::Port(BusId bus, Side side) {
  if (bus >= num_buses_) return nullptr;
  return &buses_[bus].ports[static_cast<std::size_t>(side)];
}

Status SimCanNetwork::SetBitRates(BusId bus, const BusBitRates& rates) {
  if (bus >= num_buses_ || rates.nominal_bps == 0 || rates.data_bps == 0) {
    return Status::kInvalidInput;
  }
  buses_[bus].rates = rates;
  return Status::kOk;
}

TimeNs SimCanNetwork::busy_ns(BusId bus) const { return bus < num_buses_ ? buses_[bus].busy_ns : 0; }

void SimCanNetwork::ResetLoad() {
  for (Bus& bus : buses_) bus.busy_ns = 0;
}

Status SimCanNetwork::SetBusOff(BusId bus, bool off) {
  if (bus >= num_buses_) return Status::kInvalidInput;
  Bus& b = buses_[bus];
  if (off && !b.bus_off) {
    for (SimCanPort& port : b.ports) {
      port.rx_.Clear();
      ++port.counters_.bus_off_events;
      port.counters_.state = BusState::kBusOff;
    }
  } else if (!off) {
    for (SimCanPort& port : b.ports) port.counters_.state = BusState::kErrorActive;
  }
  b.bus_off = off;
  return Status::kOk;
}

Status SimCanNetwork::DropNext(BusId bus, Side from, std::uint32_t can_id, std::uint32_t count) {
  if (bus >= num_buses_) return Status::kInvalidInput;
  buses_[bus].drop[static_cast<std::size_t>(from)] = DropRule{can_id, count};
  return Status::kOk;
}

void SimCanNetwork::Deliver(Bus& bus, Side from, const CanFrame& frame) {
  bus.busy_ns += FrameBusTimeNs(frame, bus.rates);
  DropRule& rule = bus.drop[static_cast<std::size_t>(from)];
  if (rule.remaining > 0 && rule.can_id == frame.id) {
    --rule.remaining;
    return;  // lost on the wire: sent (and counted as bus time) but never received
  }
  SimCanPort& to = bus.ports[from == Side::kController ? 1 : 0];
  CanFrame stamped = frame;
  stamped.timestamp_ns = clock_ != nullptr ? clock_->Now() : 0;
  if (!to.rx_.Push(stamped)) {
    ++to.counters_.rx_overflow;
    to.overflow_pending_ = true;
  }
}

IoResult SimCanPort::Send(std::span<const CanFrame> frames) {
  SimCanNetwork::Bus& bus = network_->buses_[bus_];
  if (bus.bus_off) return IoResult{Status::kBusOff, 0};
  std::size_t sent = 0;
  for (const CanFrame& frame : frames) {
    if (!IsValidFrame(frame)) return IoResult{Status::kInvalidInput, sent};
    network_->Deliver(bus, side_, frame);
    ++counters_.tx_frames;
    ++sent;
  }
  return IoResult{Status::kOk, sent};
}

IoResult SimCanPort::Receive(std::span<CanFrame> out) {
  if (network_->buses_[bus_].bus_off) return IoResult{Status::kBusOff, 0};
  std::size_t n = 0;
  while (n < out.size() && rx_.Pop(&out[n])) ++n;  // bounded by out.size()
  counters_.rx_frames += n;
  Status status = Status::kOk;
  if (overflow_pending_) {
    status = Status::kOverflow;
    overflow_pending_ = false;
  }
  return IoResult{status, n};
}

}  // namespace fw::hal::sim
