// can_frame.h: one CAN frame (classic or FD payload), bus ids and the frame-length rules.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/time.h"

namespace fw::hal {

// Index of a CAN bus in the robot's wiring (0 .. kMaxBuses-1). A back end maps it to an
// interface (can0, vcan3, an in-memory bus).
using BusId = std::uint8_t;
inline constexpr std::size_t kMaxBuses = 8;

inline constexpr std::size_t kCanClassicMaxLen = 8;  // ISO 11898-1 classic data field, bytes
inline constexpr std::size_t kCanFdMaxLen = 64;      // ISO 11898-1:2015 FD data field, bytes
inline constexpr std::uint32_t kCanStdIdMask = 0x7FFu;        // 11-bit base identifier
inline constexpr std::uint32_t kCanExtIdMask = 0x1FFFFFFFu;   // 29-bit extended identifier

// Frame flags (bit set in CanFrame::flags).
inline constexpr std::uint8_t kCanFlagExtended = 1u << 0;  // 29-bit identifier
inline constexpr std::uint8_t kCanFlagFd = 1u << 1;        // CAN FD frame (FDF bit)
inline constexpr std::uint8_t kCanFlagBrs = 1u << 2;       // FD bit-rate switch in the data phase
inline constexpr std::uint8_t kCanFlagRtr = 1u << 3;       // classic remote request (no data)
inline constexpr std::uint8_t kCanFlagError = 1u << 4;     // error frame reported by a back end

// A CAN frame as the HAL moves it. Plain data; value-initialised it is a classic, empty frame
// with id 0. `len` is the number of payload bytes (not the DLC code); for FD frames it must be
// one of 0..8, 12, 16, 20, 24, 32, 48, 64. `timestamp_ns` is set by the back end on receive
// (monotonic time of arrival) and ignored on send.
struct CanFrame {
  std::uint32_t id = 0;
  std::uint8_t len = 0;
  std::uint8_t flags = 0;
  TimeNs timestamp_ns = 0;
  std::array<std::uint8_t, kCanFdMaxLen> data{};

  constexpr bool extended() const { return (flags & kCanFlagExtended) != 0; }
  constexpr bool fd() const { return (flags & kCanFlagFd) != 0; }
  constexpr bool brs() const { return (flags & kCanFlagBrs) != 0; }
};

// DLC code (0..15) for an FD payload length; lengths between the allowed sizes round up.
// Returns 15 for len > 48 (so len > 64 is the caller's error; check IsValidFrame).
std::uint8_t CanFdDlcForLen(std::size_t len);
// Payload length for a DLC code 0..15 (FD table; codes 9..15 -> 12..64). Codes > 15 give 64.
std::size_t CanFdLenForDlc(std::uint8_t dlc);
// Smallest allowed FD payload length >= len (len <= 64), e.g. 10 -> 12, 25 -> 32.
std::size_t CanFdRoundUpLen(std::size_t len);
// True when id fits the identifier format, len is an allowed length for the frame type,
// FD-only flags are only set on FD frames, and an RTR frame is classic.
bool IsValidFrame(const CanFrame& frame);

}  // namespace fw::hal
