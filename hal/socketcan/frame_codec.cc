// frame_codec.cc: HAL CanFrame <-> Linux struct can_frame / canfd_frame.
#include "hal/socketcan/frame_codec.h"

#include <cstring>

namespace fw::hal::socketcan {

std::size_t EncodeWireFrame(const CanFrame& frame, canfd_frame* wire) {
  std::memset(wire, 0, sizeof(*wire));
  if ((frame.flags & kCanFlagError) != 0 || !IsValidFrame(frame)) return 0;
  canid_t id = frame.id;
  if (frame.extended()) id |= CAN_EFF_FLAG;
  if ((frame.flags & kCanFlagRtr) != 0) id |= CAN_RTR_FLAG;
  wire->can_id = id;
  wire->len = frame.len;
  std::memcpy(wire->data, frame.data.data(), frame.len);
  if (frame.fd()) {
    if (frame.brs()) wire->flags = CANFD_BRS;
    return CANFD_MTU;
  }
  // struct can_frame shares the first 16 bytes with struct canfd_frame: can_id, len (can_dlc),
  // __pad, __res0, len8_dlc, data[8]; `flags` sits where can_frame has __pad and stays 0.
  return CAN_MTU;
}

WireKind DecodeWireFrame(const canfd_frame& wire, std::size_t nbytes, CanFrame* out) {
  *out = CanFrame{};
  if (nbytes != CAN_MTU && nbytes != CANFD_MTU) return WireKind::kMalformed;
  if ((wire.can_id & CAN_ERR_FLAG) != 0) return WireKind::kError;
  CanFrame f;
  const bool extended = (wire.can_id & CAN_EFF_FLAG) != 0;
  f.id = wire.can_id & (extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  if (extended) f.flags |= kCanFlagExtended;
  if (nbytes == CANFD_MTU) {
    f.flags |= kCanFlagFd;
    if ((wire.flags & CANFD_BRS) != 0) f.flags |= kCanFlagBrs;
  } else if ((wire.can_id & CAN_RTR_FLAG) != 0) {
    f.flags |= kCanFlagRtr;
  }
  if (wire.len > (nbytes == CANFD_MTU ? CANFD_MAX_DLEN : CAN_MAX_DLEN)) return WireKind::kMalformed;
  f.len = wire.len;
  // A remote request carries a length code but no data bytes.
  if ((f.flags & kCanFlagRtr) == 0) std::memcpy(f.data.data(), wire.data, f.len);
  if (!IsValidFrame(f)) return WireKind::kMalformed;
  *out = f;
  return WireKind::kData;
}

}  // namespace fw::hal::socketcan
