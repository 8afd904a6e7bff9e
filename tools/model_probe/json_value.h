// json_value.h: a small strict JSON reader for the model probe's input lines (host tool).
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace model_probe {

class JsonError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct JsonValue {
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject };
  Kind kind = Kind::kNull;
  bool boolean = false;
  double number = 0.0;   // NaN/Infinity/-Infinity tokens are read (and left to the caller)
  std::string text;
  std::vector<JsonValue> items;
  std::map<std::string, JsonValue> members;
};

// Parses one complete JSON value (surrounding white space allowed). Throws JsonError with the
// character offset of the problem.
JsonValue ParseJson(const std::string& text);

}  // namespace model_probe
