// vcan_link_test.cc: the SocketCAN back end against the real kernel's virtual CAN driver: link
// down/up, interface removal and return, kernel filters, error states, waiting with a deadline.
// Runs only inside the vcan bench: FW_VCAN_LINK_TESTS names an FD vcan interface this suite may
// take down, delete and re-create (root, CAN modules loaded, `ip` at hand); elsewhere every
// test is skipped (the host kernel has no CAN). Processes start slowly in the bench kernel, so
// the tests run as few `ip` commands as they can.
#include <gtest/gtest.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <unistd.h>

#include <array>
#include <cstdlib>
#include <cstring>
#include <string>

#include "hal/socketcan/bus_waiter.h"
#include "hal/socketcan/socketcan_bus.h"

namespace fw::hal::socketcan {
namespace {

const char* kIf = "";

bool Enabled() {
  const char* v = std::getenv("FW_VCAN_LINK_TESTS");
  if (v == nullptr || v[0] == '\0') return false;
  kIf = v;
  return true;
}
int Sh(const std::string& cmd) { return std::system((cmd + " >/dev/null 2>&1").c_str()); }

CanFrame Frame(std::uint32_t id) {
  CanFrame f;
  f.id = id;
  f.len = 2;
  f.data[0] = static_cast<std::uint8_t>(id);
  return f;
}

class VcanLinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!Enabled()) GTEST_SKIP() << "needs the vcan bench kernel (FW_VCAN_LINK_TESTS=IFNAME)";
    ASSERT_NE(if_nametoindex(kIf), 0u) << kIf << " must exist";
  }
  static SocketCanOptions Opts() {
    SocketCanOptions o;
    o.ifname = kIf;
    o.fd = true;
    o.reopen_interval_calls = 5;
    return o;
  }
  // Injects an error frame as a CAN driver would report it.
  static void InjectError(canid_t classes, std::uint8_t ctrl) {
    const int s = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    ASSERT_GE(s, 0);
    sockaddr_can addr;
    std::memset(&addr, 0, sizeof(addr));
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(if_nametoindex(kIf));
    ASSERT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
    can_frame f;
    std::memset(&f, 0, sizeof(f));
    f.can_id = CAN_ERR_FLAG | classes;
    f.can_dlc = CAN_ERR_DLC;
    f.data[1] = ctrl;
    EXPECT_EQ(::write(s, &f, sizeof(f)), static_cast<ssize_t>(sizeof(f)));
    ::close(s);
  }
  // Frames reach other sockets from the kernel's softirq, a moment after the send returns.
  static void Settle(const SocketCanBus& bus) {
    const SocketCanBus* one[] = {&bus};
    std::uint32_t mask = 0;
    fw::IgnoreStatus(WaitReadable(one, MonotonicNowNs() + 500 * kNsPerMs, &mask), "a timeout is fine: the caller pulls whatever arrived");
  }
  std::array<CanFrame, 16> rx_{};
};

TEST_F(VcanLinkTest, LinkDownIsUnavailableAndTrafficResumesWhenUp) {
  SocketCanBus a;
  SocketCanBus b;
  ASSERT_EQ(a.Open(Opts()), Status::kOk);
  ASSERT_EQ(b.Open(Opts()), Status::kOk);
  ASSERT_EQ(Sh(std::string("ip link set ") + kIf + " down"), 0);
  const std::array<CanFrame, 1> one = {Frame(3)};
  EXPECT_EQ(a.Send(one).status, Status::kUnavailable);
  EXPECT_EQ(b.Receive(rx_).status, Status::kUnavailable);
  EXPECT_GE(a.stats().link_down_events, 1u);
  ASSERT_EQ(Sh(std::string("ip link set ") + kIf + " up"), 0);
  EXPECT_EQ(a.Send(one).status, Status::kOk);
  Settle(b);
  const IoResult r = b.Receive(rx_);
  EXPECT_EQ(r.status, Status::kOk);
  EXPECT_EQ(r.count, 1u);
}

TEST_F(VcanLinkTest, ARemovedInterfaceIsReopenedWhenItReturns) {
  SocketCanBus a;
  ASSERT_EQ(a.Open(Opts()), Status::kOk);
  const int first_index = a.ifindex();
  ASSERT_EQ(Sh(std::string("ip link del dev ") + kIf), 0);
  EXPECT_EQ(a.Receive(rx_).status, Status::kUnavailable);
  EXPECT_EQ(a.socket_fd(), -1);
  EXPECT_EQ(a.stats().vanished_events, 1u);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(a.Receive(rx_).status, Status::kUnavailable);
  EXPECT_GE(a.stats().reopen_attempts, 2u);
  ASSERT_EQ(Sh(std::string("ip link add dev ") + kIf + " mtu 72 type vcan && ip link set " + kIf + " up"), 0);
  for (int i = 0; i < 10 && a.socket_fd() < 0; ++i) a.Receive(rx_);
  ASSERT_GE(a.socket_fd(), 0);
  EXPECT_EQ(a.stats().reopens, 1u);
  EXPECT_NE(a.ifindex(), first_index);
  SocketCanBus b;
  ASSERT_EQ(b.Open(Opts()), Status::kOk);
  const std::array<CanFrame, 1> one = {Frame(4)};
  ASSERT_EQ(b.Send(one).count, 1u);
  Settle(a);
  const IoResult r = a.Receive(rx_);
  EXPECT_EQ(r.status, Status::kOk);
  EXPECT_EQ(r.count, 1u);
}

TEST_F(VcanLinkTest, KernelFiltersDropUnlistedIds) {
  SocketCanBus tx;
  SocketCanBus rx;
  const IdFilter filters[] = {{0x000, 0x7FF, false}, {0x120, 0x7F0, false}};
  SocketCanOptions o = Opts();
  o.filters = filters;
  ASSERT_EQ(tx.Open(Opts()), Status::kOk);
  ASSERT_EQ(rx.Open(o), Status::kOk);
  CanFrame ext0 = Frame(0);
  ext0.flags = kCanFlagExtended;
  const std::array<CanFrame, 5> frames = {Frame(0x000), Frame(0x001), Frame(0x12F), Frame(0x130), ext0};
  ASSERT_EQ(tx.Send(frames).count, 5u);
  const std::array<CanFrame, 1> marker = {Frame(0x121)};  // passes: ends the wait below
  ASSERT_EQ(tx.Send(marker).count, 1u);
  std::size_t n = 0;
  for (int i = 0; i < 10 && n < 3; ++i) {
    Settle(rx);
    n += rx.Receive(std::span<CanFrame>(rx_).subspan(n)).count;
  }
  ASSERT_EQ(n, 3u);
  EXPECT_EQ(rx_[2].id, 0x121u);
  const IoResult r{Status::kOk, n - 1};
  ASSERT_EQ(r.count, 2u);
  EXPECT_EQ(rx_[0].id, 0x000u);
  EXPECT_FALSE(rx_[0].extended());
  EXPECT_EQ(rx_[1].id, 0x12Fu);
}

TEST_F(VcanLinkTest, ErrorFramesWalkTheStatesThroughTheRealKernel) {
  SocketCanBus bus;
  ASSERT_EQ(bus.Open(Opts()), Status::kOk);
  InjectError(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING);
  Settle(bus);
  bus.Receive(rx_);
  EXPECT_EQ(bus.Counters().state, BusState::kErrorWarning);
  InjectError(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE);
  InjectError(CAN_ERR_ACK, 0);
  Settle(bus);
  bus.Receive(rx_);
  if (bus.stats().errors.no_ack == 0) {
    Settle(bus);
    bus.Receive(rx_);
  }
  EXPECT_EQ(bus.Counters().state, BusState::kErrorPassive);
  EXPECT_EQ(bus.stats().errors.no_ack, 1u);
  InjectError(CAN_ERR_BUSOFF, 0);
  Settle(bus);
  EXPECT_EQ(bus.Receive(rx_).status, Status::kBusOff);
  InjectError(CAN_ERR_RESTARTED, 0);
  Settle(bus);
  EXPECT_EQ(bus.Receive(rx_).status, Status::kOk);
  EXPECT_EQ(bus.Counters().error_frames, 5u);
  EXPECT_EQ(bus.Counters().bus_off_events, 1u);
}

TEST_F(VcanLinkTest, WaitReadableHonoursTheDeadlineAndWakesForFrames) {
  SocketCanBus a;
  SocketCanBus b;
  ASSERT_EQ(a.Open(Opts()), Status::kOk);
  ASSERT_EQ(b.Open(Opts()), Status::kOk);
  const SocketCanBus* buses[] = {&b};
  std::uint32_t mask = 7;
  const TimeNs t0 = MonotonicNowNs();
  ASSERT_EQ(WaitReadable(buses, t0 + 5 * kNsPerMs, &mask), Status::kOk);
  const TimeNs waited = MonotonicNowNs() - t0;
  EXPECT_EQ(mask, 0u);
  EXPECT_GE(waited, 5 * kNsPerMs) << "never returns before the deadline";
  const std::array<CanFrame, 1> one = {Frame(9)};
  ASSERT_EQ(a.Send(one).count, 1u);
  const TimeNs t1 = MonotonicNowNs();
  ASSERT_EQ(WaitReadable(buses, t1 + 2000 * kNsPerMs, &mask), Status::kOk);
  EXPECT_EQ(mask, 1u);
  EXPECT_LT(MonotonicNowNs() - t1, 1000 * kNsPerMs) << "a pending frame ends the wait early";
  std::printf("[ info ] a 5 ms wait took %.1f ms on this kernel\n", static_cast<double>(waited) / 1e6);
}

}  // namespace
}  // namespace fw::hal::socketcan
