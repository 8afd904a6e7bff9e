// operator_key.cc: the operator key file reader (open, permission check, strict hex parse).
#include "firmware/app/operator_key.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>


namespace fw::app {
namespace {

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

Status LoadOperatorKeyFile(const char* path, op::HmacKey* key, char* error, std::size_t error_cap) {
  if (path == nullptr || key == nullptr || error == nullptr || error_cap == 0) return Status::kInvalidInput;
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    std::snprintf(error, error_cap, "%s: cannot open the key file: %s", path, std::strerror(errno));
    return Status::kNotFound;
  }
  struct stat st{};
  if (::fstat(fd, &st) != 0 || (st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    std::snprintf(error, error_cap, "%s: the key file must not be accessible by group or others (chmod 600)", path);
    ::close(fd);
    return Status::kInvalidInput;
  }
  std::array<char, 2 * kMaxOperatorKeyBytes + 2> text{};
  std::size_t n = 0;
  for (int k = 0; k < 16 && n < text.size(); ++k) {  // bounded: a few short reads at most
    const ssize_t got = ::read(fd, text.data() + n, text.size() - n);
    if (got <= 0) break;
    n += static_cast<std::size_t>(got);
  }
  ::close(fd);
  if (n > 0 && text[n - 1] == '\n') --n;
  if (n > 2 * kMaxOperatorKeyBytes || n < 2 * kMinOperatorKeyBytes || n % 2 != 0) {
    std::snprintf(error, error_cap, "%s: expected one line of %zu to %zu hex digits (an even count)", path,
                  2 * kMinOperatorKeyBytes, 2 * kMaxOperatorKeyBytes);
    return Status::kParseError;
  }
  std::array<std::uint8_t, kMaxOperatorKeyBytes> bytes{};
  for (std::size_t i = 0; i < n; i += 2) {
    const int hi = HexDigit(text[i]), lo = HexDigit(text[i + 1]);
    if (hi < 0 || lo < 0) {
      std::snprintf(error, error_cap, "%s: character %zu is not a hex digit", path, hi < 0 ? i + 1 : i + 2);
      return Status::kParseError;
    }
    bytes[i / 2] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  if (key->Set(bytes.data(), n / 2) != Status::kOk) {
    std::snprintf(error, error_cap, "%s: key rejected", path);
    return Status::kParseError;
  }
  error[0] = '\0';
  return Status::kOk;
}

}  // namespace fw::app
