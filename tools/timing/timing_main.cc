// timing_main.cc: fw-timing, per-tick instruction counts of the robot's controller replaying
// recordings under callgrind, per component (tick probe marks), with a budget check.
//
//   valgrind --tool=callgrind --instr-atstart=no --collect-atstart=no --callgrind-out-file=CG
//       fw-timing --callgrind-out CG --recording NAME=FILE [...] [--report FILE] [--per-tick FILE]
//               [--budget FILE] [--ticks N]
// tools/timing/run_timing.sh (make timing) runs it like that. Prints the report (also to
// --report), then the budget lines. Exit status: 0; 1 when a budget is exceeded (naming the
// component); 2 for bad usage, unreadable files or when not run under callgrind.
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/app/robot_controller.h"
#include "firmware/app/tick_record.h"
#include "tools/replay/replay_loop.h"
#include "tools/timing/callgrind_sink.h"
#include "tools/timing/timing_report.h"

namespace {

fw::app::RobotController g_controller;

class CostHooks final : public fw::replay::TickHooks {
 public:
  CostHooks(fw::timing::CallgrindSink* sink, fw::timing::RecordingCosts* costs) : sink_(sink), costs_(costs) {}
  void BeforeTick(std::uint64_t) override { sink_->BeginTick(); }
  void AfterTick(std::uint64_t tick, fw::Status) override {
    costs_->tick_index.push_back(tick);
    costs_->ticks.push_back(sink_->tick());
  }

 private:
  fw::timing::CallgrindSink* sink_;
  fw::timing::RecordingCosts* costs_;
};

int Fail(const std::string& message) {
  std::fprintf(stderr, "fw-timing: %s\n", message.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string cg_out, report_path, per_tick_path, budget_path;
  std::vector<std::pair<std::string, std::string>> recordings;
  std::uint64_t max_ticks = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    const bool v = i + 1 < argc;
    if (k == "--callgrind-out" && v) {
      cg_out = argv[++i];
    } else if (k == "--recording" && v) {
      const std::string spec = argv[++i];
      const std::size_t eq = spec.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size()) return Fail("--recording needs NAME=FILE");
      recordings.emplace_back(spec.substr(0, eq), spec.substr(eq + 1));
    } else if (k == "--report" && v) {
      report_path = argv[++i];
    } else if (k == "--per-tick" && v) {
      per_tick_path = argv[++i];
    } else if (k == "--budget" && v) {
      budget_path = argv[++i];
    } else if (k == "--ticks" && v) {
      max_ticks = std::strtoull(argv[++i], nullptr, 10);
    } else {
      return Fail("unknown or incomplete option " + k);
    }
  }
  if (cg_out.empty() || recordings.empty()) return Fail("usage: see tools/timing/timing_main.cc");
  if (!fw::timing::CallgrindSink::UnderValgrind()) {
    return Fail("not running under valgrind --tool=callgrind (use make timing or tools/timing/run_timing.sh)");
  }
  std::vector<fw::timing::BudgetEntry> budget;
  if (!budget_path.empty()) {
    std::ifstream f(budget_path);
    std::stringstream text;
    text << f.rdbuf();
    std::string error;
    if (!f || !fw::timing::ParseBudget(text.str(), &budget, &error)) return Fail(budget_path + ": " + error);
  }

  fw::timing::CallgrindSink sink(cg_out);
  fw::timing::CallgrindSink::StartInstrumentation();
  fw::probe::SetSink(&sink);
  if (!sink.Calibrate()) return Fail(sink.error());

  std::vector<fw::timing::RecordingCosts> costs(recordings.size());
  for (std::size_t r = 0; r < recordings.size(); ++r) {
    fw::timing::RecordingCosts& c = costs[r];
    c.name = recordings[r].first;
    std::string error;
    if (!fw::timing::CoverageOf(recordings[r].second, max_ticks, &c.coverage, &error)) return Fail(error);
    fw::app::TickReader header;
    if (header.Open(recordings[r].second.c_str()) == fw::Status::kOk) {
      c.source = std::string(header.header().source.data()) + ", " + header.header().controller.data();
    }
    const fw::Status cs = fw::app::ConfigureFromRecording(recordings[r].second.c_str(), &g_controller);
    if (cs != fw::Status::kOk) return Fail(recordings[r].second + ": cannot configure the controller: " + fw::StatusName(cs));
    fw::replay::ReplayOptions options;
    options.max_ticks = max_ticks;
    options.check_recorded = true;
    CostHooks hooks(&sink, &c);
    fw::replay::ReplayStats stats;
    if (!fw::replay::Replay(&g_controller, recordings[r].second, "", options, &hooks, &stats, &error)) return Fail(error);
    if (sink.failed()) return Fail(sink.error());
    if (stats.recorded_mismatches > 0) {
      return Fail(recordings[r].second + ": the replay differs from the recorded commands at tick " +
                  std::to_string(stats.first_mismatch_tick) + " (recording made by another controller build?)");
    }
  }
  fw::probe::SetSink(nullptr);

  char title[256];
  std::snprintf(title, sizeof(title),
                "fw-timing: the robot controller (firmware/app/robot_controller.h), instructions counted by "
                "callgrind at the tick probe marks (marking overhead %llu instructions per segment removed)",
                static_cast<unsigned long long>(sink.overhead_per_segment()));
  fw::timing::WriteReport(stdout, title, costs);
  if (!report_path.empty()) {
    std::FILE* f = std::fopen(report_path.c_str(), "w");
    if (f == nullptr) return Fail("cannot write " + report_path);
    fw::timing::WriteReport(f, title, costs);
    std::fclose(f);
  }
  if (!per_tick_path.empty()) {
    std::FILE* f = std::fopen(per_tick_path.c_str(), "w");
    if (f == nullptr) return Fail("cannot write " + per_tick_path);
    fw::timing::WritePerTick(f, costs);
    std::fclose(f);
  }
  if (budget.empty()) return 0;
  std::printf("\n");
  const int failures = fw::timing::CheckBudget(stdout, budget, costs, budget_path);
  if (failures > 0) {
    std::printf("timing: FAIL: %d budget%s exceeded\n", failures, failures == 1 ? "" : "s");
    return 1;
  }
  std::printf("timing: ok: every component within its budget\n");
  return 0;
}
