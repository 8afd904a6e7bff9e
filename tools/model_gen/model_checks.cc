// model_checks.cc: input, capacity, name and namespace checks of model-gen.
#include "tools/model_gen/model_checks.h"

#include <sys/stat.h>

#include <array>
#include <cstdio>

#include "hal/robot_io_limits.h"

namespace model_gen {
namespace {

// The name with control characters shown as \xNN (for the message itself).
std::string Printable(const std::string& s) {
  std::string out;
  for (char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7F) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\x%02x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out;
}

bool HasControl(const std::string& s) {
  for (char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7F) return true;
  }
  return false;
}

std::string CheckName(const char* what, const std::string& name, bool token) {
  if (name.empty()) return std::string(what) + " with an empty name";
  if (HasControl(name)) {
    return std::string(what) + " '" + Printable(name) +
           "': the name holds a control character (a newline?), which cannot go into the generated C++";
  }
  if (token && name.find_first_of(" \t") != std::string::npos) {
    return std::string(what) + " '" + name + "': the name holds a blank; joint names are tokens of fw-robot's "
           "configuration (firmware/app/robot_config.h)";
  }
  return std::string();
}

}  // namespace

std::string CheckInputFile(const std::string& path, const std::string& bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return path + " is a directory, not a URDF file";
  if (bytes.empty()) return path + " is empty";
  const std::size_t nul = bytes.find('\0');
  if (nul != std::string::npos) {
    return path + " is not a text file (a NUL byte at offset " + std::to_string(nul) + ")";
  }
  return std::string();
}

std::string CheckJointCapacity(const GenModel& m) {
  if (m.joints.size() <= fw::hal::kMaxJoints) return std::string();
  return "robot '" + m.robot_name + "' has " + std::to_string(m.joints.size()) +
         " moving joints; the firmware holds at most " + std::to_string(fw::hal::kMaxJoints) +
         " (hal::kMaxJoints in hal/robot_io_limits.h: sensor and command frames and the fixed-size matrices are "
         "sized by it)";
}

std::string CheckNames(const GenModel& m) {
  std::string e = CheckName("robot", m.robot_name, false);
  for (const GenJoint& j : m.joints) {
    if (e.empty()) e = CheckName("joint", j.name, true);
  }
  for (const GenBody& b : m.bodies) {
    if (e.empty()) e = CheckName("link", b.name, false);
  }
  for (const GenFrame& f : m.frames) {
    if (e.empty()) e = CheckName("frame", f.name, false);
  }
  for (const GenCapsule& c : m.capsules) {
    if (e.empty()) e = CheckName("collision", c.name, false);
  }
  return e;
}

std::string CheckNamespace(const std::string& name) {
  static const std::array<const char*, 96> kKeywords = {
      "alignas", "alignof", "and", "and_eq", "asm", "auto", "bitand", "bitor", "bool", "break", "case", "catch",
      "char", "char8_t", "char16_t", "char32_t", "class", "compl", "concept", "const", "consteval", "constexpr",
      "constinit", "const_cast", "continue", "co_await", "co_return", "co_yield", "decltype", "default", "delete",
      "do", "double", "dynamic_cast", "else", "enum", "explicit", "export", "extern", "false", "float", "for",
      "friend", "goto", "if", "inline", "int", "long", "mutable", "namespace", "new", "noexcept", "not", "not_eq",
      "nullptr", "operator", "or", "or_eq", "private", "protected", "public", "register", "reinterpret_cast",
      "requires", "return", "short", "signed", "sizeof", "static", "static_assert", "static_cast", "struct",
      "switch", "template", "this", "thread_local", "throw", "true", "try", "typedef", "typeid", "typename",
      "union", "unsigned", "using", "virtual", "void", "volatile", "wchar_t", "while", "xor", "xor_eq", "final",
      "override", "import", "module"};
  const std::string shown = "'" + Printable(name) + "'";
  if (name.empty()) return "--namespace needs a name";
  auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  if (!alpha(name[0])) return "--namespace " + shown + " is not a C++ identifier (it must start with a letter or _)";
  for (char c : name) {
    if (!alpha(c) && !(c >= '0' && c <= '9')) {
      return "--namespace " + shown + " is not a C++ identifier (letters, digits and _ only)";
    }
  }
  for (const char* k : kKeywords) {
    if (name == k) return "--namespace " + shown + " is a C++ keyword";
  }
  if (name.find("__") != std::string::npos || (name[0] == '_' && name.size() > 1 && name[1] >= 'A' && name[1] <= 'Z')) {
    return "--namespace " + shown + " is reserved for the implementation (no __, no _ + capital)";
  }
  return std::string();
}

}  // namespace model_gen
