// hmac_sha256_test.cc: SHA-256 against FIPS 180-4 / NIST example digests and HMAC-SHA256
// against all seven RFC 4231 test cases (the Python hashlib/hmac oracle is
// tests/tools/teleop/teleop_oracle_test.py).
#include "firmware/operator/hmac_sha256.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

namespace fw::op {
namespace {

std::string Hex(const std::uint8_t* p, std::size_t n) {
  std::string s;
  char b[3];
  for (std::size_t i = 0; i < n; ++i) {
    std::snprintf(b, sizeof b, "%02x", p[i]);
    s += b;
  }
  return s;
}

std::string ShaHex(const std::string& m) {
  std::uint8_t d[32];
  Sha256Digest(reinterpret_cast<const std::uint8_t*>(m.data()), m.size(), d);
  return Hex(d, 32);
}

std::string HmacHex(const std::vector<std::uint8_t>& key, const std::string& m) {
  HmacKey k;
  EXPECT_EQ(k.Set(key.data(), key.size()), Status::kOk);
  std::uint8_t t[32];
  HmacSha256(k, reinterpret_cast<const std::uint8_t*>(m.data()), m.size(), t);
  return Hex(t, 32);
}

TEST(Sha256, NistExampleDigests) {
  EXPECT_EQ(ShaHex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(ShaHex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(ShaHex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(ShaHex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, StreamingEqualsOneShotAcrossBlockBoundaries) {
  std::string m;
  for (int i = 0; i < 300; ++i) m += static_cast<char>(i * 7 + 3);
  for (std::size_t split : {0u, 1u, 55u, 56u, 63u, 64u, 65u, 128u, 299u}) {
    Sha256 h;
    h.Update(reinterpret_cast<const std::uint8_t*>(m.data()), split);
    h.Update(reinterpret_cast<const std::uint8_t*>(m.data()) + split, m.size() - split);
    std::uint8_t d[32];
    h.Final(d);
    EXPECT_EQ(Hex(d, 32), ShaHex(m)) << "split " << split;
  }
}

TEST(HmacSha256, Rfc4231TestCases) {
  EXPECT_EQ(HmacHex(std::vector<std::uint8_t>(20, 0x0b), "Hi There"),
            "b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7");
  EXPECT_EQ(HmacHex({'J', 'e', 'f', 'e'}, "what do ya want for nothing?"),
            "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843");
  EXPECT_EQ(HmacHex(std::vector<std::uint8_t>(20, 0xaa), std::string(50, '\xdd')),
            "773ea91e36800e46854db8ebd09181a72959098b3ef8c122d9635514ced565fe");
  std::vector<std::uint8_t> k4;
  for (int i = 1; i <= 25; ++i) k4.push_back(static_cast<std::uint8_t>(i));
  EXPECT_EQ(HmacHex(k4, std::string(50, '\xcd')), "82558a389a443c0ea4cc819899f2083a85f0faa3e578f8077a2e3ff46729665b");
  // Test case 5 is specified truncated to 128 bits.
  EXPECT_EQ(HmacHex(std::vector<std::uint8_t>(20, 0x0c), "Test With Truncation").substr(0, 32),
            "a3b6167473100ee06e0c796c2955552b");
  EXPECT_EQ(HmacHex(std::vector<std::uint8_t>(131, 0xaa), "Test Using Larger Than Block-Size Key - Hash Key First"),
            "60e431591ee0b67f0d8a26aacbf5b77f8e0bc6213728c5140546040f0ee37f54");
  EXPECT_EQ(HmacHex(std::vector<std::uint8_t>(131, 0xaa),
                    "This is a test using a larger than block-size key and a larger than block-size data. The key "
                    "needs to be hashed before being used by the HMAC algorithm."),
            "9b09ffa71b942fcb27635fbcd5b0e944bfdc63644f0713938a7f51535c3a35e2");
}

TEST(HmacSha256, KeyBoundsAndTagCompare) {
  HmacKey k;
  std::uint8_t b[kMaxKeyBytes + 1] = {};
  EXPECT_EQ(k.Set(b, 0), Status::kInvalidInput);
  EXPECT_EQ(k.Set(b, kMaxKeyBytes + 1), Status::kInvalidInput);
  EXPECT_FALSE(k.set());
  EXPECT_EQ(k.Set(b, kMaxKeyBytes), Status::kOk);
  std::uint8_t a[32] = {}, c[32] = {};
  EXPECT_TRUE(TagsEqual(a, c));
  for (int i = 0; i < 32; ++i) {
    c[i] = 1;
    EXPECT_FALSE(TagsEqual(a, c)) << i;
    c[i] = 0;
  }
}

}  // namespace
}  // namespace fw::op
