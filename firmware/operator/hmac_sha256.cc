// hmac_sha256.cc: HMAC-SHA256, H((K ^ opad) || H((K ^ ipad) || m)) (RFC 2104 section 2).
#include "firmware/operator/hmac_sha256.h"

namespace fw::op {

Status HmacKey::Set(const std::uint8_t* bytes, std::size_t n) {
  if (bytes == nullptr || n == 0 || n > kMaxKeyBytes) return Status::kInvalidInput;
  block_.fill(0);
  if (n > kSha256BlockBytes) {
    Sha256Digest(bytes, n, block_.data());
  } else {
    for (std::size_t i = 0; i < n; ++i) block_[i] = bytes[i];
  }
  set_ = true;
  return Status::kOk;
}

void HmacSha256(const HmacKey& key, const std::uint8_t* data, std::size_t n, std::uint8_t* tag) {
  std::array<std::uint8_t, kSha256BlockBytes> pad{};
  std::array<std::uint8_t, kSha256DigestBytes> inner{};
  Sha256 h;
  for (std::size_t i = 0; i < pad.size(); ++i) pad[i] = static_cast<std::uint8_t>(key.block()[i] ^ 0x36u);
  h.Update(pad.data(), pad.size());
  h.Update(data, n);
  h.Final(inner.data());
  for (std::size_t i = 0; i < pad.size(); ++i) pad[i] = static_cast<std::uint8_t>(key.block()[i] ^ 0x5cu);
  h.Update(pad.data(), pad.size());
  h.Update(inner.data(), inner.size());
  h.Final(tag);
}

bool TagsEqual(const std::uint8_t* a, const std::uint8_t* b) {
  std::uint8_t diff = 0;
  for (std::size_t i = 0; i < kMacBytes; ++i) diff = static_cast<std::uint8_t>(diff | (a[i] ^ b[i]));
  return diff == 0;
}

}  // namespace fw::op
