// replay_main.cc: fw-replay, the deterministic replay runner: a tick recording (from `sim
// --record` or the robot) through the robot's controller alone, no ODE, no buses.
//
//   fw-replay --in RECORDING [--out COMMANDS] [--pace-us N] [--jitter-us N] [--seed N]
//             [--ticks N] [--no-check]
//   fw-replay --compare A B [--tolerance-ulp N] [--tolerance-abs X]
// The first form writes the command stream (a tick file with commands) and prints
//   replay: ticks=N non_ok=N recorded_compared=N recorded_mismatches=N digest=HEX
// and exits 1 when the outputs differ from the commands stored in the recording (the run that
// recorded it used the same controller, so a faithful replay reproduces them bit for bit). The
// controller is configured with the variant stored in the recording's header.
// The second compares two command streams and prints
//   compare: ticks=N identical=yes|no differing_ticks=N differing_values=N max_abs=X max_ulp=N
// exiting 0 when identical (or when every value is within --tolerance-ulp ULPs, or within
// --tolerance-abs X in the command's own units: rad, rad/s, Nm, Nm/rad, Nms/rad), 1 otherwise. Status 2: bad usage/files.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "firmware/app/replay_loop.h"
#include "firmware/controller/controller.h"
#include "firmware/controller/controller_variant.h"
#include "tools/replay/pacing_hooks.h"
#include "tools/replay/stream_compare.h"

namespace {

fw::controller::Controller g_controller;
fw::app::ReplayLoop g_loop;

bool ToU64(const char* s, std::uint64_t* out) {
  char* end = nullptr;
  const unsigned long long v = std::strtoull(s, &end, 10);
  if (end == s || *end != '\0') return false;
  *out = v;
  return true;
}

int Usage() {
  std::fprintf(stderr,
               "usage: fw-replay --in RECORDING [--out COMMANDS] [--pace-us N] [--jitter-us N] [--seed N] [--ticks N] "
               "[--no-check]\n       fw-replay --compare A B [--tolerance-ulp N] [--tolerance-abs X]\n");
  return 2;
}

int Compare(const std::string& a, const std::string& b, std::uint64_t tolerance_ulp, double tolerance_abs) {
  fw::replay::StreamDiff d;
  std::string error;
  if (!fw::replay::CompareStreams(a, b, &d, &error)) {
    std::fprintf(stderr, "fw-replay: %s\n", error.c_str());
    return 2;
  }
  std::printf(
      "compare: ticks=%llu identical=%s same_length=%s differing_ticks=%llu first_differing_tick=%llu "
      "status_mismatches=%llu differing_values=%llu max_abs=%.3g max_ulp=%llu%s%s\n",
      static_cast<unsigned long long>(d.ticks), d.identical() ? "yes" : "no", d.same_length ? "yes" : "no",
      static_cast<unsigned long long>(d.differing_ticks), static_cast<unsigned long long>(d.first_differing_tick),
      static_cast<unsigned long long>(d.status_mismatches), static_cast<unsigned long long>(d.differing_values),
      d.max_abs_diff, static_cast<unsigned long long>(d.max_ulp_diff), d.max_field.empty() ? "" : " at=",
      d.max_field.c_str());
  const bool within = d.same_length && d.status_mismatches == 0 &&
                      (d.max_ulp_diff <= tolerance_ulp || d.max_abs_diff <= tolerance_abs);
  return d.identical() || within ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string in, out, cmp_a, cmp_b;
  fw::app::ReplayOptions options;
  std::uint32_t pace_us = 0, jitter_us = 0;
  std::uint64_t jitter_seed = 1;
  std::uint64_t tolerance_ulp = 0;
  double tolerance_abs = -1.0;  // < 0: not used
  for (int i = 1; i < argc; ++i) {
    const char* k = argv[i];
    const bool v = i + 1 < argc;
    std::uint64_t x = 0;
    if (std::strcmp(k, "--in") == 0 && v) {
      in = argv[++i];
    } else if (std::strcmp(k, "--out") == 0 && v) {
      out = argv[++i];
    } else if (std::strcmp(k, "--compare") == 0 && i + 2 < argc) {
      cmp_a = argv[++i];
      cmp_b = argv[++i];
    } else if (std::strcmp(k, "--tolerance-ulp") == 0 && v && ToU64(argv[++i], &x)) {
      tolerance_ulp = x;
    } else if (std::strcmp(k, "--tolerance-abs") == 0 && v) {
      tolerance_abs = std::strtod(argv[++i], nullptr);
    } else if (std::strcmp(k, "--pace-us") == 0 && v && ToU64(argv[++i], &x) && x <= 1000000) {
      pace_us = static_cast<std::uint32_t>(x);
    } else if (std::strcmp(k, "--jitter-us") == 0 && v && ToU64(argv[++i], &x) && x <= 1000000) {
      jitter_us = static_cast<std::uint32_t>(x);
    } else if (std::strcmp(k, "--seed") == 0 && v && ToU64(argv[++i], &x)) {
      jitter_seed = x;
    } else if (std::strcmp(k, "--ticks") == 0 && v && ToU64(argv[++i], &x)) {
      options.max_ticks = x;
    } else if (std::strcmp(k, "--no-check") == 0) {
      options.check_recorded = false;
    } else {
      std::fprintf(stderr, "fw-replay: unknown or incomplete option %s\n", k);
      return Usage();
    }
  }
  if (!cmp_a.empty()) return Compare(cmp_a, cmp_b, tolerance_ulp, tolerance_abs);
  if (in.empty()) return Usage();
  fw::controller::ControllerVariant variant_value;
  fw::Status cs = fw::app::ReadRecordingVariant(in.c_str(), &variant_value);
  if (cs == fw::Status::kOk) cs = fw::app::ConfigureFromRecording(in.c_str(), &g_controller);
  if (cs != fw::Status::kOk) {
    std::fprintf(stderr, "fw-replay: %s: cannot configure the controller from its header (%s)\n", in.c_str(),
                 fw::StatusName(cs));
    return 2;
  }
  fw::replay::PacingHooks pacing(pace_us, jitter_us, jitter_seed);
  const fw::Status rs = g_loop.Run(in.c_str(), out.empty() ? nullptr : out.c_str(), &g_controller, options, &pacing);
  if (rs != fw::Status::kOk) {
    const bool on_output = g_loop.failure() == fw::app::ReplayFailure::kOpenOutput ||
                           g_loop.failure() == fw::app::ReplayFailure::kWriteOutput;
    std::fprintf(stderr, "fw-replay: %s: %s after tick %llu (%s)\n", on_output ? out.c_str() : in.c_str(),
                 fw::app::ReplayFailureName(g_loop.failure()), static_cast<unsigned long long>(g_loop.stats().ticks),
                 fw::StatusName(rs));
    return 2;
  }
  const fw::app::ReplayStats& stats = g_loop.stats();
  char variant[96];
  if (!fw::controller::FormatControllerVariant(variant_value, variant, sizeof(variant))) variant[sizeof(variant) - 1] = '\0';
  std::printf("replay: controller=\"%s\" ticks=%llu non_ok=%llu recorded_compared=%llu recorded_mismatches=%llu "
              "first_mismatch_tick=%llu digest=%016llx\n",
              variant, static_cast<unsigned long long>(stats.ticks),
              static_cast<unsigned long long>(stats.non_ok_steps), static_cast<unsigned long long>(stats.recorded_compared),
              static_cast<unsigned long long>(stats.recorded_mismatches),
              static_cast<unsigned long long>(stats.first_mismatch_tick), static_cast<unsigned long long>(stats.digest));
  return stats.recorded_mismatches == 0 ? 0 : 1;
}
