// stream_compare.h: compares two command streams (tick files with commands) value by value:
// bit identity, and otherwise the largest absolute and ULP differences per field.
#pragma once

#include <cstdint>
#include <string>

namespace fw::replay {

struct StreamDiff {
  std::uint64_t ticks = 0;            // ticks compared (the shorter stream's length)
  bool same_length = true;
  std::uint64_t differing_ticks = 0;  // ticks with any differing bit (status, flags, values)
  std::uint64_t first_differing_tick = 0;
  std::uint64_t status_mismatches = 0;
  std::uint64_t differing_values = 0;  // doubles that differ in any bit
  double max_abs_diff = 0.0;           // largest |a - b| over every double
  std::uint64_t max_ulp_diff = 0;      // largest distance in units in the last place
  std::string max_field;               // where the largest ULP difference is ("j12.tau_ff")
  bool identical() const { return same_length && differing_ticks == 0; }
};

// Distance in ULPs between two finite doubles (0 for identical bits; +-0 count as 1 apart).
std::uint64_t UlpDistance(double a, double b);

// false with *error when a file is not a readable command stream or the two do not match in
// joint count.
bool CompareStreams(const std::string& a_path, const std::string& b_path, StreamDiff* diff, std::string* error);

}  // namespace fw::replay
