// fixed_point.h: big-endian byte packing and linear float <-> unsigned/signed code conversions.
#pragma once

#include <cmath>
#include <cstdint>

namespace fw::drivers {

// Linear map of x in [min, max] onto the codes 0 .. 2^bits - 1, rounded to nearest and clamped
// to [0, max_code]. NaN maps to 0 (callers reject NaN before encoding). bits <= 16.
inline std::uint32_t FloatToUint(double x, double min, double max, int bits, std::uint32_t max_code) {
  const double full = static_cast<double>((1u << bits) - 1u);
  const double code = std::nearbyint((x - min) * full / (max - min));
  if (!(code > 0.0)) return 0;  // also NaN
  if (code >= static_cast<double>(max_code)) return max_code;
  return static_cast<std::uint32_t>(code);
}
// Inverse of FloatToUint (without the clamping): min + code * (max - min) / (2^bits - 1).
inline double UintToFloat(std::uint32_t code, double min, double max, int bits) {
  const double full = static_cast<double>((1u << bits) - 1u);
  return min + static_cast<double>(code) * (max - min) / full;
}

// Signed 16-bit fixed point with resolution lsb: round(x / lsb) clamped to [-32767, 32767]
// (-32768 is never sent, so the range is symmetric). *saturated is set when clamping happened.
inline std::int16_t ToFixed16(double x, double lsb, bool* saturated) {
  const double code = std::nearbyint(x / lsb);
  if (std::isnan(code)) {
    *saturated = true;
    return 0;
  }
  if (code > 32767.0) {
    *saturated = true;
    return 32767;
  }
  if (code < -32767.0) {
    *saturated = true;
    return -32767;
  }
  return static_cast<std::int16_t>(code);
}
inline double FromFixed16(std::int16_t code, double lsb) { return static_cast<double>(code) * lsb; }
// The code ToFixed16 never produces (-32768, 0x8000): a frame carrying it is malformed.
inline constexpr std::int16_t kFixed16NeverSent = -32768;
// True when one of the `count` big-endian 16-bit fields starting at p is kFixed16NeverSent.
inline bool HasNeverSentCode(const std::uint8_t* p, int count) {
  for (int i = 0; i < count; ++i) {
    if (p[2 * i] == 0x80 && p[2 * i + 1] == 0x00) return true;
  }
  return false;
}

inline void PutU16Be(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 8);
  p[1] = static_cast<std::uint8_t>(v & 0xFFu);
}
inline std::uint16_t GetU16Be(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((static_cast<std::uint16_t>(p[0]) << 8) | p[1]);
}
inline void PutI16Be(std::uint8_t* p, std::int16_t v) { PutU16Be(p, static_cast<std::uint16_t>(v)); }
inline std::int16_t GetI16Be(const std::uint8_t* p) { return static_cast<std::int16_t>(GetU16Be(p)); }

}  // namespace fw::drivers
