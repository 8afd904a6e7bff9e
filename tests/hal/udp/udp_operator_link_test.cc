// udp_operator_link_test.cc: the UDP operator link over loopback: endpoint parsing, datagrams
// both ways, nothing waiting returns at once, senders other than the peer dropped and counted,
// oversized datagrams reported with their length.
#include "hal/udp/udp_operator_link.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <vector>

namespace fw::hal::udp {
namespace {

constexpr std::uint32_t kLoopback = 0x7f000001u;

TEST(UdpEndpoint, ParsesDottedQuadAndPortAndNamesNothingElse) {
  UdpEndpoint e;
  ASSERT_EQ(ParseUdpEndpoint("127.0.0.1:47100", &e), Status::kOk);
  EXPECT_EQ(e.addr, kLoopback);
  EXPECT_EQ(e.port, 47100);
  ASSERT_EQ(ParseUdpEndpoint("10.1.255.0:1", &e), Status::kOk);
  EXPECT_EQ(e.addr, 0x0a01ff00u);
  for (const char* bad : {"", "127.0.0.1", "127.0.0.1:", "127.0.0.1:0", "127.0.0.1:65536", "256.0.0.1:5",
                          "1.2.3:4", "1.2.3.4.5:6", " 1.2.3.4:5", "1.2.3.4:5 ", "1.2.3.4:-5", "localhost:5",
                          "1.2.3.4:123456", "0001.2.3.4:5"}) {
    EXPECT_EQ(ParseUdpEndpoint(bad, &e), Status::kParseError) << bad;
  }
}

struct Pair {
  Pair() {
    int err = 0;
    EXPECT_EQ(robot.Open({kLoopback, 0}, {kLoopback, 1}, &err), Status::kOk) << err;
    EXPECT_EQ(op.Open({kLoopback, 0}, {kLoopback, robot.local_port()}, &err), Status::kOk) << err;
    // Now that both ports are known, point the robot at the operator.
    const std::uint16_t robot_port = robot.local_port();
    robot.Close();
    EXPECT_EQ(robot.Open({kLoopback, robot_port}, {kLoopback, op.local_port()}, &err), Status::kOk) << err;
  }
  // Receive with a few retries: loopback delivery is immediate but not synchronous with sendto.
  Status Take(UdpOperatorLink& l, std::uint8_t* buf, std::size_t cap, std::size_t* n) {
    for (int k = 0; k < 1000; ++k) {
      const Status s = l.Receive(buf, cap, n);
      if (s != Status::kWouldBlock) return s;
      ::usleep(1000);
    }
    return Status::kWouldBlock;
  }
  UdpOperatorLink robot, op;
};

TEST(UdpOperatorLink, DatagramsBothWaysAndNothingWaitingReturnsAtOnce) {
  Pair p;
  std::uint8_t buf[64];
  std::size_t n = 0;
  EXPECT_EQ(p.robot.Receive(buf, sizeof buf, &n), Status::kWouldBlock);
  const std::uint8_t msg[5] = {1, 2, 3, 4, 5};
  ASSERT_EQ(p.op.Send(msg, sizeof msg), Status::kOk);
  ASSERT_EQ(p.Take(p.robot, buf, sizeof buf, &n), Status::kOk);
  ASSERT_EQ(n, 5u);
  EXPECT_EQ(buf[4], 5);
  ASSERT_EQ(p.robot.Send(msg, 3), Status::kOk);
  ASSERT_EQ(p.Take(p.op, buf, sizeof buf, &n), Status::kOk);
  EXPECT_EQ(n, 3u);
  EXPECT_EQ(p.robot.Counters().rx_datagrams, 1u);
  EXPECT_EQ(p.robot.Counters().tx_datagrams, 1u);
  EXPECT_EQ(p.robot.Send(nullptr, 3), Status::kInvalidInput);
}

TEST(UdpOperatorLink, OtherSendersAreDroppedAndCounted) {
  Pair p;
  const int stranger = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(stranger, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(p.robot.local_port());
  to.sin_addr.s_addr = htonl(kLoopback);
  const std::uint8_t msg[4] = {9, 9, 9, 9};
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(::sendto(stranger, msg, sizeof msg, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to), 4);
  }
  ASSERT_EQ(p.op.Send(msg, 2), Status::kOk);  // the peer's datagram behind the strangers'
  std::uint8_t buf[16];
  std::size_t n = 0;
  ASSERT_EQ(p.Take(p.robot, buf, sizeof buf, &n), Status::kOk);
  EXPECT_EQ(n, 2u);
  EXPECT_EQ(p.robot.Counters().wrong_peer, 3u);
  ::close(stranger);
}

TEST(UdpOperatorLink, OversizedDatagramIsDroppedWithItsLength) {
  Pair p;
  std::vector<std::uint8_t> big(1500, 7);
  ASSERT_EQ(p.op.Send(big.data(), big.size()), Status::kOk);
  std::uint8_t buf[100];
  std::size_t n = 0;
  ASSERT_EQ(p.Take(p.robot, buf, sizeof buf, &n), Status::kCapacityExceeded);
  EXPECT_EQ(n, 1500u);
  EXPECT_EQ(p.robot.Counters().oversized, 1u);
  EXPECT_EQ(p.robot.Receive(buf, sizeof buf, &n), Status::kWouldBlock);
}

TEST(UdpOperatorLink, ClosedLinkIsUnavailableAndBindConflictNamesErrno) {
  UdpOperatorLink l;
  std::uint8_t buf[4];
  std::size_t n = 0;
  EXPECT_EQ(l.Receive(buf, sizeof buf, &n), Status::kUnavailable);
  EXPECT_EQ(l.Send(buf, 1), Status::kUnavailable);
  Pair p;
  int err = 0;
  EXPECT_EQ(l.Open({kLoopback, p.robot.local_port()}, {kLoopback, 1}, &err), Status::kUnavailable);
  EXPECT_NE(err, 0);
}

}  // namespace
}  // namespace fw::hal::udp
