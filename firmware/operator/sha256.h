// sha256.h: SHA-256 (FIPS 180-4), streaming, fixed-size state, no heap; the hash under the
// operator channel's HMAC (hmac_sha256.h).
//
//   Sha256 h;  h.Update(data, n);  ...;  std::array<std::uint8_t, 32> d;  h.Final(d.data());
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace fw::op {

inline constexpr std::size_t kSha256DigestBytes = 32;
inline constexpr std::size_t kSha256BlockBytes = 64;

class Sha256 {
 public:
  Sha256() { Reset(); }
  void Reset();
  // Appends n bytes (data may be null when n == 0).
  void Update(const std::uint8_t* data, std::size_t n);
  // Pads, writes the 32-byte digest to out and resets.
  void Final(std::uint8_t* out);

 private:
  void Compress(const std::uint8_t* block);

  std::array<std::uint32_t, 8> h_{};
  std::array<std::uint8_t, kSha256BlockBytes> buf_{};
  std::size_t buf_len_ = 0;
  std::uint64_t total_bytes_ = 0;
};

// One-shot digest of n bytes.
void Sha256Digest(const std::uint8_t* data, std::size_t n, std::uint8_t* out);

}  // namespace fw::op
