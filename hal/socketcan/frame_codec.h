// frame_codec.h: HAL CanFrame <-> Linux struct can_frame / canfd_frame (pure, no system calls).
#pragma once

#include <linux/can.h>

#include <cstddef>

#include "hal/can_frame.h"
#include "hal/status.h"

namespace fw::hal::socketcan {

// Writes `frame` as the kernel expects it into *wire and returns the number of bytes to send:
// CAN_MTU (16) for a classic frame, CANFD_MTU (72) for an FD frame. The identifier carries
// CAN_EFF_FLAG for 29-bit ids and CAN_RTR_FLAG for remote requests; FD frames carry CANFD_BRS
// when the HAL frame asks for a bit-rate switch. Returns 0 (and leaves *wire zeroed) when the
// frame fails hal::IsValidFrame or is an error frame (the HAL never sends those).
std::size_t EncodeWireFrame(const CanFrame& frame, canfd_frame* wire);

// What a received wire frame is.
enum class WireKind : unsigned char { kData, kError, kMalformed };

// Decodes `nbytes` of a received frame (CAN_MTU or CANFD_MTU). Data frames fill *out (id,
// len, flags; timestamp left 0). Error frames (CAN_ERR_FLAG) return kError and leave *out
// empty: the back end interprets them with error_frame.h. Any other size, or a length field
// that is not allowed for the frame type, gives kMalformed.
WireKind DecodeWireFrame(const canfd_frame& wire, std::size_t nbytes, CanFrame* out);

}  // namespace fw::hal::socketcan
