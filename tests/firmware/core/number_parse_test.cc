// number_parse_test.cc: the firmware's one number parser takes exactly the documented tokens
// (the configuration probe's id=--1 and cpu=0x-1 were read as 1 and -1 by the old code).
#include "firmware/core/number_parse.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace fw {
namespace {

constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();

Status Int(std::string_view t, std::int64_t* v, bool hex = true) { return ParseInteger(t, kMin, kMax, hex, v); }

TEST(ParseInteger, AcceptsDecimalAndHexWithOneSign) {
  std::int64_t v = 0;
  const struct {
    const char* text;
    std::int64_t value;
  } good[] = {{"0", 0},     {"42", 42},       {"+7", 7},     {"-1", -1},  {"0x10", 16},
              {"0XfF", 255}, {"-0x10", -16}, {"+0x1", 1},   {"007", 7},
              {"9223372036854775807", kMax},  {"-9223372036854775808", kMin}};
  for (const auto& g : good) {
    ASSERT_EQ(Int(g.text, &v), Status::kOk) << g.text;
    EXPECT_EQ(v, g.value) << g.text;
  }
}

TEST(ParseInteger, RejectsEverythingElse) {
  const char* bad[] = {"",    "-",    "+",   "--1", "+-1", "-+1", "0x-1", "0x+1", "0x", "-0x", "1.0", "1e3",
                       " 1",  "1 ",   "1a",  "a1",  "0b1", "inf",  "nan",  "x10", "0xg", "١"};
  for (const char* b : bad) {
    std::int64_t v = 99;
    EXPECT_EQ(Int(b, &v), Status::kParseError) << "'" << b << "'";
    EXPECT_EQ(v, 99) << "unchanged for '" << b << "'";
  }
  std::int64_t v = 99;
  EXPECT_EQ(Int(std::string_view("1\0", 2), &v), Status::kParseError) << "an embedded NUL";
  EXPECT_EQ(Int("0x10", &v, false), Status::kParseError) << "hex not allowed";
}

TEST(ParseInteger, RangeAndOverflowAreOutOfRange) {
  std::int64_t v = 99;
  EXPECT_EQ(ParseInteger("256", 1, 255, true, &v), Status::kOutOfRange);
  EXPECT_EQ(ParseInteger("0", 1, 255, true, &v), Status::kOutOfRange);
  EXPECT_EQ(ParseInteger("-1", 0, 10, true, &v), Status::kOutOfRange);
  EXPECT_EQ(Int("9223372036854775808", &v), Status::kOutOfRange);
  EXPECT_EQ(Int("-9223372036854775809", &v), Status::kOutOfRange);
  EXPECT_EQ(Int("99999999999999999999999", &v), Status::kOutOfRange);
  EXPECT_EQ(Int("0x1ffffffffffffffff", &v), Status::kOutOfRange);
  EXPECT_EQ(v, 99);
  EXPECT_EQ(ParseInteger("255", 1, 255, true, &v), Status::kOk);
  EXPECT_EQ(v, 255);
}

TEST(ParseFiniteReal, AcceptsDecimalReals) {
  const struct {
    const char* text;
    double value;
  } good[] = {{"0", 0.0},     {"1", 1.0},       {"-2.5", -2.5},  {"+3e-4", 3e-4}, {".5", 0.5},
              {"5.", 5.0},    {"1E3", 1000.0},  {"-0", -0.0},    {"1e+2", 100.0}, {"1e308", 1e308},
              {"12.5", 12.5}, {"0.000001", 1e-6}};
  for (const auto& g : good) {
    double v = 99.0;
    ASSERT_EQ(ParseFiniteReal(g.text, &v), Status::kOk) << g.text;
    EXPECT_EQ(v, g.value) << g.text;
  }
  double v = 99.0;
  ASSERT_EQ(ParseFiniteReal("1e-400", &v), Status::kOk) << "underflow is the nearest double, 0";
  EXPECT_EQ(v, 0.0);
  ASSERT_EQ(ParseFiniteReal("-0.0001e-400", &v), Status::kOk);
  EXPECT_TRUE(v == 0.0 && std::signbit(v));
}

TEST(ParseFiniteReal, RejectsNonNumbersAndOverflow) {
  const char* bad[] = {"",     "-",   "+",    ".",    "--1",  "+-1", "1e",  "1e+", "e5",  "1.2.3", "inf", "-inf",
                       "nan",  "NaN", "0x1p3", "1,5", " 1",   "1 ",  "1f",  "∞",   "1e5x"};
  for (const char* b : bad) {
    double v = 99.0;
    EXPECT_EQ(ParseFiniteReal(b, &v), Status::kParseError) << "'" << b << "'";
    EXPECT_EQ(v, 99.0) << "unchanged for '" << b << "'";
  }
  double v = 99.0;
  EXPECT_EQ(ParseFiniteReal("1e309", &v), Status::kOutOfRange);
  EXPECT_EQ(ParseFiniteReal("-1e400", &v), Status::kOutOfRange);
  EXPECT_EQ(ParseFiniteReal("1e99999999999999", &v), Status::kOutOfRange);
  EXPECT_EQ(ParseFiniteReal(std::string_view("1\0", 2), &v), Status::kParseError);
  EXPECT_EQ(v, 99.0);
}

}  // namespace
}  // namespace fw
