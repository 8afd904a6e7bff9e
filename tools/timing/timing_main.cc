// timing_main.cc: fw-timing, per-tick instruction counts of the robot's controller replaying
// recordings under callgrind, per component (tick probe marks), with a budget check.
//
//   valgrind --tool=callgrind --instr-atstart=no --collect-atstart=no --callgrind-out-file=CG
//       fw-timing --callgrind-out CG --recording NAME=FILE[@FROM] [...] [--planner]
//               [--report FILE] [--per-tick FILE] [--budget FILE] [--ticks N]
//               [--planner-calls N] [--max-qp-iterations N] [--max-ddp-iterations N]
// tools/timing/run_timing.sh (make timing) runs it like that. A recording is replayed from its
// first tick (the controller's state depends on every tick) but counted from tick FROM on (the
// ticks before run with callgrind's instrumentation off, about 50 times faster); --ticks N
// counts at most N ticks per recording. --planner adds the per-call cases of
// tools/timing/planner_cases.h (DDP replans, flywheel QP solves) as pseudo-recordings "ddp" and
// "flywheel" (--planner-calls N: the first N of each). --max-*-iterations force the iteration caps (tests). Prints the report (also to
// --report), then the budget lines. Exit status: 0; 1 when a budget is exceeded (naming the
// component); 2 for bad usage, unreadable files or when not run under callgrind.
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/app/replay_loop.h"
#include "firmware/app/tick_record.h"
#include "firmware/controller/controller.h"
#include "firmware/controller/controller_variant.h"
#include "tools/timing/planner_cases.h"
#include "tools/timing/callgrind_sink.h"
#include "tools/timing/timing_report.h"

namespace {

fw::controller::Controller g_controller;
fw::controller::ControllerConfig g_config;
fw::app::ReplayLoop g_loop;

// Counts the ticks from `from` on: before that the probe has no sink and callgrind does not
// instrument (so the warm-up ticks run fast and are not counted).
class CostHooks final : public fw::app::ReplayHooks, public fw::timing::CaseHooks {
 public:
  CostHooks(fw::probe::Probe* probe, fw::timing::CallgrindSink* sink, fw::timing::RecordingCosts* costs,
            std::uint64_t from)
      : probe_(probe), sink_(sink), costs_(costs), from_(from) {
    probe_->set_sink(nullptr);
    fw::timing::CallgrindSink::StopInstrumentation();
  }
  ~CostHooks() { probe_->set_sink(nullptr); }
  void Before(std::uint64_t tick) override {
    if (tick < from_) return;
    if (!counting_) {
      fw::timing::CallgrindSink::StartInstrumentation();
      probe_->set_sink(sink_);
      counting_ = true;
    }
    sink_->BeginTick();
  }
  void After(std::uint64_t tick, fw::Status status) override {
    if (tick < from_) return;
    costs_->tick_index.push_back(tick);
    costs_->ticks.push_back(sink_->tick());
    if (status != fw::Status::kOk) ++costs_->non_ok;
  }
  void BeforeTick(const fw::app::TickRecord& in) override { Before(in.tick); }
  void AfterTick(const fw::app::TickRecord& in, fw::Status status, const fw::hal::CommandFrame&) override {
    After(in.tick, status);
  }

 private:
  fw::probe::Probe* probe_;
  fw::timing::CallgrindSink* sink_;
  fw::timing::RecordingCosts* costs_;
  std::uint64_t from_;
  bool counting_ = false;
};

int Fail(const std::string& message) {
  std::fprintf(stderr, "fw-timing: %s\n", message.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string cg_out, report_path, per_tick_path, budget_path;
  std::vector<std::pair<std::string, std::string>> recordings;
  std::vector<std::uint64_t> from;
  std::uint64_t max_ticks = 0;
  bool planner = false;
  int planner_calls = 0;
  int max_qp_iterations = -1, max_ddp_iterations = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    const bool v = i + 1 < argc;
    if (k == "--callgrind-out" && v) {
      cg_out = argv[++i];
    } else if (k == "--recording" && v) {
      const std::string spec = argv[++i];
      const std::size_t eq = spec.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size()) return Fail("--recording needs NAME=FILE[@FROM]");
      std::string file = spec.substr(eq + 1);
      const std::size_t at = file.rfind('@');
      std::uint64_t f = 0;
      if (at != std::string::npos) {
        char* end = nullptr;
        f = std::strtoull(file.c_str() + at + 1, &end, 10);
        if (end == file.c_str() + at + 1 || *end != '\0') return Fail("--recording NAME=FILE@FROM: bad FROM");
        file.resize(at);
      }
      recordings.emplace_back(spec.substr(0, eq), file);
      from.push_back(f);
    } else if (k == "--planner") {
      planner = true;
    } else if (k == "--planner-calls" && v) {
      planner_calls = std::atoi(argv[++i]);
    } else if (k == "--max-qp-iterations" && v) {
      max_qp_iterations = std::atoi(argv[++i]);
    } else if (k == "--max-ddp-iterations" && v) {
      max_ddp_iterations = std::atoi(argv[++i]);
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
  if (cg_out.empty() || (recordings.empty() && !planner)) return Fail("usage: see tools/timing/timing_main.cc");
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
  if (!sink.Calibrate()) return Fail(sink.error());

  std::vector<fw::timing::RecordingCosts> costs(recordings.size());
  for (std::size_t r = 0; r < recordings.size(); ++r) {
    fw::timing::RecordingCosts& c = costs[r];
    c.name = recordings[r].first;
    std::string error;
    if (!fw::timing::CoverageOf(recordings[r].second, from[r], max_ticks, &c.coverage, &error)) return Fail(error);
    fw::app::TickReader header;
    if (header.Open(recordings[r].second.c_str()) == fw::Status::kOk) {
      c.source = std::string(header.header().source.data()) + ", " + header.header().controller.data();
    }
    fw::controller::ControllerVariant variant;
    fw::Status cs = fw::app::ReadRecordingVariant(recordings[r].second.c_str(), &variant);
    if (cs == fw::Status::kOk) cs = fw::controller::MakeControllerConfig(variant, &g_config);
    if (max_qp_iterations >= 0) g_config.id.max_qp_iterations = max_qp_iterations;
    if (cs == fw::Status::kOk) cs = g_controller.Configure(g_config);
    if (cs != fw::Status::kOk) return Fail(recordings[r].second + ": cannot configure the controller: " + fw::StatusName(cs));
    fw::app::ReplayOptions options;
    options.max_ticks = max_ticks > 0 ? from[r] + max_ticks : 0;
    // The recorded commands came from the default caps; forced caps change them.
    options.check_recorded = max_qp_iterations < 0;
    CostHooks hooks(&g_controller.probe(), &sink, &c, from[r]);
    const fw::Status rs = g_loop.Run(recordings[r].second.c_str(), nullptr, &g_controller, options, &hooks);
    if (rs != fw::Status::kOk) {
      return Fail(recordings[r].second + ": " + fw::app::ReplayFailureName(g_loop.failure()) + " (" + fw::StatusName(rs) + ")");
    }
    const fw::app::ReplayStats& stats = g_loop.stats();
    if (sink.failed()) return Fail(sink.error());
    if (stats.recorded_mismatches > 0) {
      return Fail(recordings[r].second + ": the replay differs from the recorded commands at tick " +
                  std::to_string(stats.first_mismatch_tick) + " (recording made by another controller build?)");
    }
  }
  if (planner) {
    for (int p = 0; p < 2; ++p) {
      costs.emplace_back();
      fw::timing::RecordingCosts& c = costs.back();
      c.name = p == 0 ? "ddp" : "flywheel";
      c.source = p == 0 ? "per call: DDP 3D three-footstep replan (tools/timing/planner_cases.h)"
                        : "per call: flywheel QP solve, 120 variables (tools/timing/planner_cases.h)";
      fw::probe::Probe probe;
      CostHooks hooks(&probe, &sink, &c, 0);
      const int bad = p == 0 ? fw::timing::RunDdpCases(probe, &hooks, max_ddp_iterations, planner_calls)
                            : fw::timing::RunFlywheelCases(probe, &hooks, planner_calls);
      if (sink.failed()) return Fail(sink.error());
      if (bad > 0) return Fail(c.name + ": " + std::to_string(bad) + " call(s) without a valid result");
      c.coverage.ticks = c.ticks.size();
    }
  }
  char title[256];
  std::snprintf(title, sizeof(title),
                "fw-timing: the robot controller (firmware/controller/controller.h), instructions counted by "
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
