// can_timing_test.cc: worst-case frame lengths against published figures and hand counts.
#include "hal/can_timing.h"

#include <gtest/gtest.h>

namespace fw::hal {
namespace {

CanFrame Frame(std::uint8_t len, std::uint8_t flags) {
  CanFrame f;
  f.len = len;
  f.flags = flags;
  return f;
}

TEST(CanTiming, ClassicMatchesDavis2007) {
  // Davis, Burns, Bril, Lukkien 2007, Sec. 3: 11-bit ids, 8 data bytes: 135 bits worst case;
  // 29-bit ids: 160 bits. 0 bytes: 47 + 8 = 55 (11-bit).
  EXPECT_EQ(WorstCaseFrameBits(Frame(8, 0)).nominal_bits, 135u);
  EXPECT_EQ(WorstCaseFrameBits(Frame(8, kCanFlagExtended)).nominal_bits, 160u);
  EXPECT_EQ(WorstCaseFrameBits(Frame(0, 0)).nominal_bits, 55u);
  EXPECT_EQ(WorstCaseFrameBits(Frame(6, 0)).nominal_bits, 115u);
  EXPECT_EQ(WorstCaseFrameBits(Frame(8, 0)).data_bits, 0u);
  // At 1 Mbit/s a bit is 1 us.
  EXPECT_EQ(FrameBusTimeNs(Frame(8, 0), BusBitRates{1000000, 1000000}), 135000);
}

TEST(CanTiming, FdHandCount) {
  // 8 bytes, 11-bit id, BRS. Nominal: SOF..BRS 17 + stuff floor(16/4)=4 + CRC delim, ACK,
  // ACK delim, EOF 7, IFS 3 (13) = 34. Data: ESI+DLC 5 + 64 + stuff (floor((17+5+64-1)/4)=21
  // minus 4) 17 + stuff count 4 + CRC-17 + 6 fixed stuff bits = 113.
  const FrameBits b8 = WorstCaseFrameBits(Frame(8, kCanFlagFd | kCanFlagBrs));
  EXPECT_EQ(b8.nominal_bits, 34u);
  EXPECT_EQ(b8.data_bits, 113u);
  // 24 bytes uses CRC-21 and 7 fixed stuff bits: 5 + 192 + (floor(213/4)=53 - 4) + 4 + 21 + 7.
  const FrameBits b24 = WorstCaseFrameBits(Frame(24, kCanFlagFd | kCanFlagBrs));
  EXPECT_EQ(b24.nominal_bits, 34u);
  EXPECT_EQ(b24.data_bits, 5u + 192u + 49u + 4u + 21u + 7u);
  // Without BRS every bit is nominal.
  const FrameBits nobrs = WorstCaseFrameBits(Frame(8, kCanFlagFd));
  EXPECT_EQ(nobrs.nominal_bits, 147u);
  EXPECT_EQ(nobrs.data_bits, 0u);
  // 1 Mbit/s nominal, 8 Mbit/s data: 34 us + ceil(113 / 8 us) = 34000 + 14125 ns.
  EXPECT_EQ(FrameBusTimeNs(Frame(8, kCanFlagFd | kCanFlagBrs), BusBitRates{1000000, 8000000}),
            34000 + 14125);
}

TEST(CanTiming, FdIsShorterThanClassicOnlyWithBrs) {
  // The FD frame is longer than classic at one rate (bigger CRC, fixed stuff bits) and wins
  // only by switching the data phase to a higher rate.
  const BusBitRates one{1000000, 1000000};
  const BusBitRates five{1000000, 5000000};
  EXPECT_GT(FrameBusTimeNs(Frame(8, kCanFlagFd), one), FrameBusTimeNs(Frame(8, 0), one));
  EXPECT_LT(FrameBusTimeNs(Frame(8, kCanFlagFd | kCanFlagBrs), five),
            FrameBusTimeNs(Frame(8, 0), one) / 2);
}

}  // namespace
}  // namespace fw::hal
