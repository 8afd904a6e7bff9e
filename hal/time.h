// time.h: the HAL's time vocabulary: monotonic nanoseconds as a signed 64-bit count.
#pragma once

#include <cstdint>

namespace fw::hal {

// Monotonic time in nanoseconds since an arbitrary epoch (start of the process or of a
// simulation episode). Signed, so differences are plain subtractions; 2^63 ns is 292 years.
using TimeNs = std::int64_t;

inline constexpr TimeNs kNsPerUs = 1000;
inline constexpr TimeNs kNsPerMs = 1000 * kNsPerUs;
inline constexpr TimeNs kNsPerS = 1000 * kNsPerMs;

// Seconds (double) from nanoseconds; exact for |t| < 2^53 ns (104 days).
constexpr double NsToSeconds(TimeNs t_ns) { return static_cast<double>(t_ns) * 1e-9; }

}  // namespace fw::hal
