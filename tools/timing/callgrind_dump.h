// callgrind_dump.h: reads the event total of one callgrind dump file ("summary:" / "totals:").
#pragma once

#include <cstdint>
#include <string>

namespace fw::timing {

// Parses the text of a callgrind output file; true with *ir = the first number of its
// "summary:" line (or "totals:" when there is no summary). With the default event set that
// number is Ir, the instructions executed while collection was on.
bool ParseCallgrindTotal(const std::string& text, std::uint64_t* ir);

// Reads and parses a dump file; false when it cannot be read or parsed.
bool ReadCallgrindTotal(const std::string& path, std::uint64_t* ir);

}  // namespace fw::timing
