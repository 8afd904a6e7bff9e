// number_parse.h: strict, locale-free, heap-free parsing of one whole token as an integer or a
// finite real (the firmware side's one number parser: fw-robot's configuration and options).
#pragma once

#include <cstdint>
#include <string_view>

#include "hal/status.h"

namespace fw {

// The whole token must be the number: no blanks, no trailing characters, no NUL.
//
// Integers: an optional single sign, then decimal digits, or (when hex is allowed) 0x / 0X and
// hex digits ("-0x10" is -16; "--1", "+-1", "0x-1", "0x", "1.0", "" are not integers).
// kOk with *out set; kParseError when the token is not an integer; kOutOfRange when it is one
// but lies outside [lo, hi] (or outside int64 altogether); *out is unchanged then.
Status ParseInteger(std::string_view token, std::int64_t lo, std::int64_t hi, bool allow_hex, std::int64_t* out);

// Reals: an optional single sign, decimal digits with an optional point and exponent
// ("1", "-2.5", "+3e-4", ".5"); no "inf", "nan", hex floats. kOk with *out set; kParseError when
// the token is not a number; kOutOfRange when its magnitude overflows a double; *out unchanged
// then. A value too small for a double (1e-400) gives 0 with the sign kept (kOk).
Status ParseFiniteReal(std::string_view token, double* out);

}  // namespace fw
