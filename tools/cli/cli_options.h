// cli_options.h: the host tools' CLI11 conventions: strict number validators (the firmware's one
// number grammar, firmware/core/number_parse.h), "PROGRAM: message" errors with exit status 2,
// --help on stdout with exit status 0.
//
//   CLI::App app{"what the tool does", "qpsolve"};
//   app.add_option("--repeat", repeat, "timed runs")->check(tools_cli::Integer(1, 100000));
//   app.add_option("--reg", reg, "regularisation")->check(tools_cli::Real(0.0, 1e6));
//   if (const int rc = tools_cli::Parse(app, argc, argv); rc >= 0) return rc;
//
// CLI11's own conversions are looser than the tools want (strtoull takes "-1" as 2^64 - 1 and
// "010" as octal; strtod takes "nan", and CLI::Range lets NaN through), so every number option
// carries one of these validators: they run on the text before the conversion and rewrite it to a
// canonical form that the conversion reads back exactly.
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <string>

#include "firmware/core/number_parse.h"

namespace tools_cli {

// A whole decimal number in [lo, hi] (one sign, no hex, no exponent).
inline CLI::Validator Integer(std::int64_t lo, std::int64_t hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        std::int64_t v = 0;
        const fw::Status s = fw::ParseInteger(text, lo, hi, /*allow_hex=*/false, &v);
        if (s == fw::Status::kOutOfRange) return "'" + text + "' is outside " + range;
        if (s != fw::Status::kOk) return "'" + text + "' is not a whole number";
        text = std::to_string(v);
        return std::string();
      },
      "INT in " + range);
}

// A finite decimal real in [lo, hi] ("nan", "inf", "1e400", "abc" are refused).
inline CLI::Validator Real(double lo, double hi) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "[%g, %g]", lo, hi);
  const std::string range = buf;
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        double v = 0.0;
        if (fw::ParseFiniteReal(text, &v) != fw::Status::kOk) return "'" + text + "' is not a finite number";
        if (!(v >= lo && v <= hi)) return "'" + text + "' is outside " + range;
        char out[64];
        std::snprintf(out, sizeof(out), "%.17g", v);
        text = out;
        return std::string();
      },
      "NUMBER in " + range);
}

// "NAME@N" (a fault schedule: joint or bus NAME at cycle N): true with both parts when NAME is
// non-empty and N a whole number >= 0.
inline bool SplitNameAt(const std::string& text, std::string* name, std::int64_t* n) {
  const std::size_t at = text.rfind('@');
  if (at == std::string::npos || at == 0) return false;
  *name = text.substr(0, at);
  return fw::ParseInteger(std::string_view(text).substr(at + 1), 0, INT64_MAX, /*allow_hex=*/false, n) == fw::Status::kOk;
}
inline CLI::Validator NameAtCount() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::string name;
        std::int64_t n = 0;
        return SplitNameAt(text, &name, &n) ? std::string() : "'" + text + "' is not NAME@N (N a whole number)";
      },
      "NAME@N");
}

// Parses the command line. Returns -1 to go on; otherwise the exit status after printing: 0 for
// --help (on stdout), 2 for a usage error ("PROGRAM: message" and a hint, on stderr).
inline int Parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::ParseError& e) {
    std::cerr << app.get_name() << ": " << e.what() << "\n(see " << app.get_name() << " --help)\n";
    return 2;
  }
  return -1;
}

}  // namespace tools_cli
