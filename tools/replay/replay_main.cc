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
// --out is written to a temporary file next to it and renamed when complete, so an existing
// file is never left half-written; an --out that is the --in file is refused.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "firmware/app/replay_loop.h"
#include "firmware/controller/controller.h"
#include "firmware/controller/controller_variant.h"
#include "tools/replay/pacing_hooks.h"
#include "firmware/app/tick_record.h"
#include "tools/cli/cli_options.h"
#include "tools/replay/stream_compare.h"

namespace {

fw::controller::Controller g_controller;
fw::app::ReplayLoop g_loop;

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

// True when both paths name the same existing file (hard links and other spellings included).
bool SameFile(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace

int main(int argc, char** argv) {
  std::string in, out;
  std::vector<std::string> compare;
  fw::app::ReplayOptions options;
  std::uint32_t pace_us = 0, jitter_us = 0;
  std::uint64_t jitter_seed = 1;
  std::uint64_t tolerance_ulp = 0;
  double tolerance_abs = -1.0;  // < 0: not used
  bool no_check = false;
  CLI::App app{"Replays a tick recording through the robot's controller alone (no plant, no buses) and writes its "
               "command stream; or compares two command streams.",
               "fw-replay"};
  auto* in_opt = app.add_option("--in", in, "recording to replay (sim --record, or the robot)")->check(CLI::ExistingFile);
  app.add_option("--out", out, "write the command stream here (a tick file with commands)")->needs(in_opt);
  auto* cmp_opt = app.add_option("--compare", compare, "compare two command streams A B")->expected(2)->excludes(in_opt);
  app.add_option("--pace-us", pace_us, "pause between ticks, us")->check(tools_cli::Integer(0, 1000000))->needs(in_opt);
  app.add_option("--jitter-us", jitter_us, "extra random pause in [0, N] us")->check(tools_cli::Integer(0, 1000000))->needs(in_opt);
  app.add_option("--seed", jitter_seed, "seed of the jitter")->check(tools_cli::Integer(0, INT64_MAX))->needs(in_opt);
  app.add_option("--ticks", options.max_ticks, "replay at most N ticks (0: all)")->check(tools_cli::Integer(0, INT64_MAX))->needs(in_opt);
  app.add_flag("--no-check", no_check, "do not compare with the commands stored in the recording")->needs(in_opt);
  app.add_option("--tolerance-ulp", tolerance_ulp, "--compare: equal within N ULPs")->check(tools_cli::Integer(0, INT64_MAX))->needs(cmp_opt);
  app.add_option("--tolerance-abs", tolerance_abs, "--compare: equal within X in the command's units")
      ->check(tools_cli::Real(0.0, 1e300))
      ->needs(cmp_opt);
  app.footer("Exit status: 0 same commands (or identical streams), 1 different, 2 bad usage or files.");
  if (const int rc = tools_cli::Parse(app, argc, argv); rc >= 0) return rc;
  options.check_recorded = !no_check;
  if (!compare.empty()) return Compare(compare[0], compare[1], tolerance_ulp, tolerance_abs);
  if (in.empty()) {
    std::fprintf(stderr, "fw-replay: --in RECORDING or --compare A B is required\n(see fw-replay --help)\n");
    return 2;
  }
  if (!out.empty() && SameFile(in, out)) {
    std::fprintf(stderr, "fw-replay: --out %s is the --in file: refusing to overwrite the recording\n", out.c_str());
    return 2;
  }
  {
    fw::app::TickReader probe;  // the header's own reason, when there is one
    if (probe.Open(in.c_str()) != fw::Status::kOk) {
      std::fprintf(stderr, "fw-replay: %s: %s\n", in.c_str(), probe.error());
      return 2;
    }
  }
  fw::controller::ControllerVariant variant_value;
  fw::Status cs = fw::app::ReadRecordingVariant(in.c_str(), &variant_value);
  if (cs == fw::Status::kOk) cs = fw::app::ConfigureFromRecording(in.c_str(), &g_controller);
  if (cs != fw::Status::kOk) {
    std::fprintf(stderr, "fw-replay: %s: cannot configure the controller from its header (%s)\n", in.c_str(),
                 fw::StatusName(cs));
    return 2;
  }
  // Written under a temporary name and renamed when complete.
  const std::string tmp = out.empty() ? std::string() : out + ".tmp" + std::to_string(::getpid());
  fw::replay::PacingHooks pacing(pace_us, jitter_us, jitter_seed);
  const fw::Status rs = g_loop.Run(in.c_str(), tmp.empty() ? nullptr : tmp.c_str(), &g_controller, options, &pacing);
  if (rs != fw::Status::kOk) {
    if (!tmp.empty()) std::remove(tmp.c_str());
    const bool on_output = g_loop.failure() == fw::app::ReplayFailure::kOpenOutput ||
                           g_loop.failure() == fw::app::ReplayFailure::kWriteOutput;
    const char* reason = on_output ? "" : g_loop.reader_error();
    std::fprintf(stderr, "fw-replay: %s: %s after tick %llu%s%s (%s)\n", on_output ? out.c_str() : in.c_str(),
                 fw::app::ReplayFailureName(g_loop.failure()), static_cast<unsigned long long>(g_loop.stats().ticks),
                 reason[0] != '\0' ? ": " : "", reason, fw::StatusName(rs));
    return 2;
  }
  if (!tmp.empty() && std::rename(tmp.c_str(), out.c_str()) != 0) {
    std::perror(("fw-replay: cannot rename " + tmp + " to " + out).c_str());
    std::remove(tmp.c_str());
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
