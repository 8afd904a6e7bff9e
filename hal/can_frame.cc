// can_frame.cc: CAN FD length/DLC tables and the frame validity rule.
#include "hal/can_frame.h"

namespace fw::hal {
namespace {
// ISO 11898-1:2015 Table 5: DLC 9..15 encode 12, 16, 20, 24, 32, 48, 64 bytes.
constexpr std::array<std::uint8_t, 16> kFdLenOfDlc = {0, 1, 2, 3, 4, 5, 6, 7, 8,
                                                      12, 16, 20, 24, 32, 48, 64};
}  // namespace

std::uint8_t CanFdDlcForLen(std::size_t len) {
  for (std::uint8_t dlc = 0; dlc < 16; ++dlc) {
    if (kFdLenOfDlc[dlc] >= len) return dlc;
  }
  return 15;
}

std::size_t CanFdLenForDlc(std::uint8_t dlc) { return dlc < 16 ? kFdLenOfDlc[dlc] : 64; }

std::size_t CanFdRoundUpLen(std::size_t len) {
  return len > kCanFdMaxLen ? kCanFdMaxLen : CanFdLenForDlc(CanFdDlcForLen(len));
}

bool IsValidFrame(const CanFrame& frame) {
  const std::uint32_t mask = frame.extended() ? kCanExtIdMask : kCanStdIdMask;
  if ((frame.id & ~mask) != 0) return false;
  if (frame.fd()) {
    if ((frame.flags & kCanFlagRtr) != 0) return false;
    return frame.len <= kCanFdMaxLen && CanFdRoundUpLen(frame.len) == frame.len;
  }
  if ((frame.flags & kCanFlagBrs) != 0) return false;
  return frame.len <= kCanClassicMaxLen;
}

}  // namespace fw::hal
