// callgrind_dump.cc: the total of a callgrind dump.
#include "tools/timing/callgrind_dump.h"

#include <cstdio>
#include <cstdlib>

namespace fw::timing {
namespace {

bool NumberAfter(const std::string& text, const std::string& key, std::uint64_t* out) {
  std::size_t pos = 0;
  while ((pos = text.find(key, pos)) != std::string::npos) {
    if (pos == 0 || text[pos - 1] == '\n') {
      const char* s = text.c_str() + pos + key.size();
      while (*s == ' ' || *s == '\t') ++s;
      char* end = nullptr;
      const unsigned long long v = std::strtoull(s, &end, 10);
      if (end == s) return false;
      *out = v;
      return true;
    }
    pos += key.size();
  }
  return false;
}

}  // namespace

bool ParseCallgrindTotal(const std::string& text, std::uint64_t* ir) {
  return NumberAfter(text, "summary:", ir) || NumberAfter(text, "totals:", ir);
}

bool ReadCallgrindTotal(const std::string& path, std::uint64_t* ir) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  std::string text;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0) text.append(buf, n);
  std::fclose(f);
  return ParseCallgrindTotal(text, ir);
}

}  // namespace fw::timing
