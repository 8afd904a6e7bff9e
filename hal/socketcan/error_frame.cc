// error_frame.cc: interpretation of SocketCAN error frames and the bus state they imply.
#include "hal/socketcan/error_frame.h"

#include <linux/can/error.h>

namespace fw::hal::socketcan {

ErrorReport DecodeErrorFrame(const canfd_frame& wire) {
  const canid_t id = wire.can_id;
  ErrorReport r;
  r.tx_timeout = (id & CAN_ERR_TX_TIMEOUT) != 0;
  r.lost_arbitration = (id & CAN_ERR_LOSTARB) != 0;
  r.controller = (id & CAN_ERR_CRTL) != 0;
  r.protocol = (id & CAN_ERR_PROT) != 0;
  r.transceiver = (id & CAN_ERR_TRX) != 0;
  r.no_ack = (id & CAN_ERR_ACK) != 0;
  r.bus_off = (id & CAN_ERR_BUSOFF) != 0;
  r.bus_error = (id & CAN_ERR_BUSERROR) != 0;
  r.restarted = (id & CAN_ERR_RESTARTED) != 0;
  if (r.controller) {
    const std::uint8_t c = wire.data[1];
    r.rx_overflow = (c & CAN_ERR_CRTL_RX_OVERFLOW) != 0;
    r.tx_overflow = (c & CAN_ERR_CRTL_TX_OVERFLOW) != 0;
    r.warning = (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0;
    r.passive = (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0;
    r.back_to_active = (c & CAN_ERR_CRTL_ACTIVE) != 0;
  }
  r.tx_error_count = wire.data[6];
  r.rx_error_count = wire.data[7];
  return r;
}

BusState NextBusState(BusState current, const ErrorReport& r) {
  if (r.bus_off) return BusState::kBusOff;
  if (r.restarted || r.back_to_active) return BusState::kErrorActive;
  if (current == BusState::kBusOff) return BusState::kBusOff;
  if (r.passive) return BusState::kErrorPassive;
  if (r.warning) return BusState::kErrorWarning;
  return current;
}

void AccumulateErrorCounts(const ErrorReport& r, ErrorCounts* c) {
  c->bus_off += r.bus_off ? 1 : 0;
  c->restarted += r.restarted ? 1 : 0;
  c->warning += r.warning ? 1 : 0;
  c->passive += r.passive ? 1 : 0;
  c->back_to_active += r.back_to_active ? 1 : 0;
  c->no_ack += r.no_ack ? 1 : 0;
  c->protocol += r.protocol ? 1 : 0;
  c->lost_arbitration += r.lost_arbitration ? 1 : 0;
  c->transceiver += r.transceiver ? 1 : 0;
  c->tx_timeout += r.tx_timeout ? 1 : 0;
  c->bus_error += r.bus_error ? 1 : 0;
  c->controller_rx_overflow += r.rx_overflow ? 1 : 0;
  c->controller_tx_overflow += r.tx_overflow ? 1 : 0;
}

}  // namespace fw::hal::socketcan
