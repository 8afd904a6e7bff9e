// number_parse.cc: whole-token integer and real parsing (std::from_chars after a grammar check).
#include "firmware/core/number_parse.h"

#include <charconv>
#include <cmath>
#include <system_error>

namespace fw {
namespace {

bool IsDigit(char c, int base) {
  if (c >= '0' && c <= '9') return true;
  return base == 16 && ((c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'));
}

}  // namespace

Status ParseInteger(std::string_view t, std::int64_t lo, std::int64_t hi, bool allow_hex, std::int64_t* out) {
  bool negative = false;
  if (!t.empty() && (t.front() == '+' || t.front() == '-')) {
    negative = t.front() == '-';
    t.remove_prefix(1);
  }
  int base = 10;
  if (allow_hex && t.size() >= 2 && t[0] == '0' && (t[1] == 'x' || t[1] == 'X')) {
    base = 16;
    t.remove_prefix(2);
  }
  if (t.empty()) return Status::kParseError;
  for (char c : t) {
    if (!IsDigit(c, base)) return Status::kParseError;  // also a second sign, a blank, a NUL
  }
  std::uint64_t magnitude = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), magnitude, base);
  if (r.ec == std::errc::result_out_of_range) return Status::kOutOfRange;
  if (r.ec != std::errc() || r.ptr != t.data() + t.size()) return Status::kParseError;
  constexpr std::uint64_t kMaxPositive = static_cast<std::uint64_t>(INT64_MAX);
  std::int64_t value = 0;
  if (negative) {
    if (magnitude > kMaxPositive + 1) return Status::kOutOfRange;
    value = magnitude == kMaxPositive + 1 ? INT64_MIN : -static_cast<std::int64_t>(magnitude);
  } else {
    if (magnitude > kMaxPositive) return Status::kOutOfRange;
    value = static_cast<std::int64_t>(magnitude);
  }
  if (value < lo || value > hi) return Status::kOutOfRange;
  *out = value;
  return Status::kOk;
}

Status ParseFiniteReal(std::string_view t, double* out) {
  // Grammar: [sign] (digits [. [digits]] | . digits) [(e|E) [sign] digits].
  std::size_t i = 0;
  const bool negative = !t.empty() && t[0] == '-';
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) ++i;
  const std::size_t mantissa_begin = i;
  std::size_t int_digits = 0, frac_digits = 0;
  while (i < t.size() && IsDigit(t[i], 10)) ++i, ++int_digits;
  std::size_t point = std::string_view::npos;
  if (i < t.size() && t[i] == '.') {
    point = i++;
    while (i < t.size() && IsDigit(t[i], 10)) ++i, ++frac_digits;
  }
  if (int_digits + frac_digits == 0) return Status::kParseError;
  const std::size_t mantissa_end = i;
  long long exponent = 0;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    bool exp_negative = false;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) exp_negative = t[i++] == '-';
    std::size_t exp_digits = 0;
    while (i < t.size() && IsDigit(t[i], 10)) {
      if (exponent < 100000) exponent = exponent * 10 + (t[i] - '0');  // saturates far beyond any double
      ++i, ++exp_digits;
    }
    if (exp_digits == 0) return Status::kParseError;
    if (exp_negative) exponent = -exponent;
  }
  if (i != t.size()) return Status::kParseError;

  const std::size_t begin = t[0] == '+' ? 1 : 0;  // from_chars takes '-' but no '+'
  double value = 0.0;
  const auto r = std::from_chars(t.data() + begin, t.data() + t.size(), value, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range) {
    // Decimal exponent of the first non-zero digit decides: overflow, or underflow to zero.
    long long first = 0;
    bool nonzero = false;
    long long position = static_cast<long long>(int_digits) - 1;  // power of ten of the first digit
    for (std::size_t k = mantissa_begin; k < mantissa_end; ++k) {
      if (k == point) continue;
      if (t[k] != '0') {
        nonzero = true;
        first = position;
        break;
      }
      --position;
    }
    if (nonzero && first + exponent > 0) return Status::kOutOfRange;
    *out = negative ? -0.0 : 0.0;
    return Status::kOk;
  }
  if (r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(value)) return Status::kParseError;
  *out = value;
  return Status::kOk;
}

}  // namespace fw
