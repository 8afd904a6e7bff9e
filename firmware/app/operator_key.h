// operator_key.h: reads the operator channel's pre-shared key file: one line of 32 to 128
// hexadecimal digits (a 16 to 64 byte key), an optional final newline, nothing else; a file
// that group or others may read is refused (like ssh's private keys). Used by fw-robot, the
// simulation and fw-teleop.
#pragma once

#include <cstddef>

#include "firmware/operator/hmac_sha256.h"
#include "hal/status.h"

namespace fw::app {

inline constexpr std::size_t kMinOperatorKeyBytes = 16;
inline constexpr std::size_t kMaxOperatorKeyBytes = 64;

// kOk and *key; kNotFound (cannot open or read), kInvalidInput (permissions), kParseError
// (content); error gets a one-line reason naming the file (never overflows).
Status LoadOperatorKeyFile(const char* path, op::HmacKey* key, char* error, std::size_t error_cap);

}  // namespace fw::app
