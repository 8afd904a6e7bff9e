// can_frame_test.cc: FD length/DLC tables and the frame validity rule.
#include "hal/can_frame.h"

#include <gtest/gtest.h>

namespace fw::hal {
namespace {

TEST(CanFrame, FdDlcTableMatchesIso11898) {
  // ISO 11898-1:2015 Table 5.
  const std::size_t lens[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  for (std::uint8_t dlc = 0; dlc < 16; ++dlc) {
    EXPECT_EQ(CanFdLenForDlc(dlc), lens[dlc]);
    EXPECT_EQ(CanFdDlcForLen(lens[dlc]), dlc);
  }
  EXPECT_EQ(CanFdRoundUpLen(9), 12u);
  EXPECT_EQ(CanFdRoundUpLen(22), 24u);
  EXPECT_EQ(CanFdRoundUpLen(33), 48u);
  EXPECT_EQ(CanFdRoundUpLen(65), 64u);
}

TEST(CanFrame, ValidityRules) {
  CanFrame f;
  EXPECT_TRUE(IsValidFrame(f));
  f.len = 8;
  EXPECT_TRUE(IsValidFrame(f));
  f.len = 9;
  EXPECT_FALSE(IsValidFrame(f)) << "classic frames carry at most 8 bytes";
  f.flags = kCanFlagFd;
  EXPECT_FALSE(IsValidFrame(f)) << "9 is not an FD length";
  f.len = 12;
  EXPECT_TRUE(IsValidFrame(f));
  f.flags = kCanFlagFd | kCanFlagBrs;
  EXPECT_TRUE(IsValidFrame(f));
  f.flags = kCanFlagBrs;
  f.len = 8;
  EXPECT_FALSE(IsValidFrame(f)) << "BRS only on FD frames";
  f.flags = 0;
  f.id = 0x800;
  EXPECT_FALSE(IsValidFrame(f)) << "base id is 11 bits";
  f.flags = kCanFlagExtended;
  EXPECT_TRUE(IsValidFrame(f));
  f.id = 0x20000000;
  EXPECT_FALSE(IsValidFrame(f)) << "extended id is 29 bits";
}

}  // namespace
}  // namespace fw::hal
