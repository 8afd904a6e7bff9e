// hmac_sha256.h: HMAC-SHA256 (RFC 2104 with FIPS 180-4 SHA-256; test vectors RFC 4231) over a
// pre-shared key held in fixed storage, and a constant-time tag comparison.
//
//   HmacKey key;  key.Set(bytes, n);            // 1..kMaxKeyBytes bytes (longer keys: hashed)
//   std::uint8_t tag[32];  HmacSha256(key, msg, len, tag);
//   if (!TagsEqual(tag, received_tag)) reject;
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/operator/sha256.h"
#include "hal/status.h"

namespace fw::op {

inline constexpr std::size_t kMacBytes = kSha256DigestBytes;
inline constexpr std::size_t kMaxKeyBytes = 256;

// The key, reduced to one SHA-256 block (RFC 2104: keys longer than the block are hashed).
class HmacKey {
 public:
  // kOk; kInvalidInput for n == 0 or n > kMaxKeyBytes (key unchanged).
  Status Set(const std::uint8_t* bytes, std::size_t n);
  bool set() const { return set_; }
  const std::array<std::uint8_t, kSha256BlockBytes>& block() const { return block_; }

 private:
  std::array<std::uint8_t, kSha256BlockBytes> block_{};
  bool set_ = false;
};

// tag = HMAC-SHA256(key, data[0..n)); 32 bytes. An unset key hashes as the all-zero block
// (callers check key.set()).
void HmacSha256(const HmacKey& key, const std::uint8_t* data, std::size_t n, std::uint8_t* tag);

// Compares two 32-byte tags in time independent of where they differ.
bool TagsEqual(const std::uint8_t* a, const std::uint8_t* b);

}  // namespace fw::op
