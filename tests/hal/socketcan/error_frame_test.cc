// error_frame_test.cc: error-frame classes and the fault-confinement state they imply
// (linux/can/error.h bit layout; ISO 11898-1 states).
#include "hal/socketcan/error_frame.h"

#include <gtest/gtest.h>
#include <linux/can/error.h>

#include <cstring>

namespace fw::hal::socketcan {
namespace {

canfd_frame Err(canid_t classes, std::uint8_t ctrl = 0) {
  canfd_frame w;
  std::memset(&w, 0, sizeof(w));
  w.can_id = CAN_ERR_FLAG | classes;
  w.len = CAN_ERR_DLC;
  w.data[1] = ctrl;
  return w;
}

TEST(ErrorFrame, ClassesAndControllerDetailsDecode) {
  canfd_frame w = Err(CAN_ERR_CRTL | CAN_ERR_ACK | CAN_ERR_CNT, CAN_ERR_CRTL_TX_PASSIVE | CAN_ERR_CRTL_RX_OVERFLOW);
  w.data[6] = 130;
  w.data[7] = 5;
  const ErrorReport r = DecodeErrorFrame(w);
  EXPECT_TRUE(r.controller);
  EXPECT_TRUE(r.no_ack);
  EXPECT_TRUE(r.passive);
  EXPECT_TRUE(r.rx_overflow);
  EXPECT_FALSE(r.warning);
  EXPECT_FALSE(r.bus_off);
  EXPECT_EQ(r.tx_error_count, 130);
  EXPECT_EQ(r.rx_error_count, 5);
  ErrorCounts c;
  AccumulateErrorCounts(r, &c);
  EXPECT_EQ(c.passive, 1u);
  EXPECT_EQ(c.no_ack, 1u);
  EXPECT_EQ(c.controller_rx_overflow, 1u);
  EXPECT_EQ(c.bus_off, 0u);
}

TEST(ErrorFrame, StateFollowsWarningPassiveBusOffAndRestart) {
  BusState s = BusState::kErrorActive;
  s = NextBusState(s, DecodeErrorFrame(Err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING)));
  EXPECT_EQ(s, BusState::kErrorWarning);
  s = NextBusState(s, DecodeErrorFrame(Err(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE)));
  EXPECT_EQ(s, BusState::kErrorPassive);
  s = NextBusState(s, DecodeErrorFrame(Err(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING)));
  EXPECT_EQ(s, BusState::kErrorWarning) << "the kernel reports decreasing levels too";
  s = NextBusState(s, DecodeErrorFrame(Err(CAN_ERR_BUSOFF)));
  EXPECT_EQ(s, BusState::kBusOff);
  s = NextBusState(s, DecodeErrorFrame(Err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE)));
  EXPECT_EQ(s, BusState::kBusOff) << "only a restart leaves bus-off";
  s = NextBusState(s, DecodeErrorFrame(Err(CAN_ERR_PROT | CAN_ERR_ACK)));
  EXPECT_EQ(s, BusState::kBusOff);
  s = NextBusState(s, DecodeErrorFrame(Err(CAN_ERR_RESTARTED)));
  EXPECT_EQ(s, BusState::kErrorActive);
  s = NextBusState(BusState::kErrorPassive, DecodeErrorFrame(Err(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE)));
  EXPECT_EQ(s, BusState::kErrorActive);
  s = NextBusState(BusState::kErrorWarning, DecodeErrorFrame(Err(CAN_ERR_ACK)));
  EXPECT_EQ(s, BusState::kErrorWarning) << "a no-ack report alone does not change the level";
}

}  // namespace
}  // namespace fw::hal::socketcan
