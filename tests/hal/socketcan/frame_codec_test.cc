// frame_codec_test.cc: HAL frames <-> Linux can_frame/canfd_frame, checked against the field
// layout of linux/can.h.
#include "hal/socketcan/frame_codec.h"

#include <gtest/gtest.h>

#include <cstring>

namespace fw::hal::socketcan {
namespace {

TEST(FrameCodec, ClassicStandardFrameIsSixteenBytesWithThePlainId) {
  CanFrame f;
  f.id = 0x123;
  f.len = 3;
  f.data[0] = 1;
  f.data[1] = 2;
  f.data[2] = 3;
  canfd_frame w;
  ASSERT_EQ(EncodeWireFrame(f, &w), CAN_MTU);
  EXPECT_EQ(w.can_id, 0x123u);
  EXPECT_EQ(w.len, 3);
  EXPECT_EQ(w.flags, 0);
  // struct can_frame view of the same bytes: can_dlc at offset 4, data at offset 8.
  can_frame c;
  std::memcpy(&c, &w, CAN_MTU);
  EXPECT_EQ(c.can_dlc, 3);
  EXPECT_EQ(c.data[2], 3);
}

TEST(FrameCodec, ExtendedRemoteAndFdFlagsMapToTheKernelBits) {
  CanFrame ext;
  ext.id = 0x1ABCDEF0;
  ext.flags = kCanFlagExtended;
  canfd_frame w;
  ASSERT_EQ(EncodeWireFrame(ext, &w), CAN_MTU);
  EXPECT_EQ(w.can_id, 0x1ABCDEF0u | CAN_EFF_FLAG);

  CanFrame rtr;
  rtr.id = 0x7FF;
  rtr.len = 2;
  rtr.flags = kCanFlagRtr;
  ASSERT_EQ(EncodeWireFrame(rtr, &w), CAN_MTU);
  EXPECT_EQ(w.can_id, 0x7FFu | CAN_RTR_FLAG);

  CanFrame fd;
  fd.id = 0x10;
  fd.len = 48;
  fd.flags = kCanFlagFd | kCanFlagBrs;
  fd.data[47] = 0xEE;
  ASSERT_EQ(EncodeWireFrame(fd, &w), CANFD_MTU);
  EXPECT_EQ(w.len, 48);
  EXPECT_EQ(w.flags, CANFD_BRS);
  EXPECT_EQ(w.data[47], 0xEE);
}

TEST(FrameCodec, InvalidAndErrorFramesAreNotEncoded) {
  canfd_frame w;
  CanFrame bad;
  bad.len = 9;  // classic: at most 8
  EXPECT_EQ(EncodeWireFrame(bad, &w), 0u);
  CanFrame fd_len;
  fd_len.flags = kCanFlagFd;
  fd_len.len = 10;  // FD lengths above 8 come in steps (12, 16, ...)
  EXPECT_EQ(EncodeWireFrame(fd_len, &w), 0u);
  CanFrame err;
  err.flags = kCanFlagError;
  EXPECT_EQ(EncodeWireFrame(err, &w), 0u);
}

TEST(FrameCodec, DecodeInvertsEncodeForEveryKind) {
  const std::uint8_t kFlags[] = {0, kCanFlagExtended, kCanFlagFd, kCanFlagFd | kCanFlagBrs,
                                 kCanFlagFd | kCanFlagExtended};
  for (std::uint8_t flags : kFlags) {
    for (std::uint8_t len : {0, 1, 8, 12, 64}) {
      CanFrame f;
      f.id = (flags & kCanFlagExtended) ? 0x1234567u : 0x456u;
      f.flags = flags;
      f.len = len;
      if (!IsValidFrame(f)) continue;
      for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(i * 3 + 1);
      canfd_frame w;
      const std::size_t n = EncodeWireFrame(f, &w);
      ASSERT_GT(n, 0u);
      CanFrame back;
      ASSERT_EQ(DecodeWireFrame(w, n, &back), WireKind::kData);
      EXPECT_EQ(back.id, f.id);
      EXPECT_EQ(back.flags, f.flags);
      EXPECT_EQ(back.len, f.len);
      EXPECT_EQ(back.data, f.data);
    }
  }
}

TEST(FrameCodec, ErrorFramesAndOddSizesAreRecognised) {
  canfd_frame w;
  std::memset(&w, 0, sizeof(w));
  w.can_id = CAN_ERR_FLAG | 0x40;
  w.len = 8;
  CanFrame out;
  EXPECT_EQ(DecodeWireFrame(w, CAN_MTU, &out), WireKind::kError);
  w.can_id = 0x10;
  EXPECT_EQ(DecodeWireFrame(w, 10, &out), WireKind::kMalformed) << "neither CAN_MTU nor CANFD_MTU";
  w.len = 9;
  EXPECT_EQ(DecodeWireFrame(w, CAN_MTU, &out), WireKind::kMalformed) << "classic len 9";
  w.len = 13;
  EXPECT_EQ(DecodeWireFrame(w, CANFD_MTU, &out), WireKind::kMalformed) << "FD len 13 is no DLC size";
}

}  // namespace
}  // namespace fw::hal::socketcan
