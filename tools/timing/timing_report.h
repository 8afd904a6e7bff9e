// timing_report.h: per-tick instruction counts of one or more recordings, their statistics
// (median and maximum per component), the budget file and its check.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "tools/timing/callgrind_sink.h"

namespace fw::timing {

// What a recording covers, from its foot force/torque frames: a foot is in contact when its
// normal force (sole frame z) exceeds kContactForce_N (about 7 % of the robot's weight:
// 150 kg x 9.81 m/s^2 = 1470 N).
inline constexpr double kContactForce_N = 100.0;
struct Coverage {
  std::uint64_t ticks = 0, double_support = 0, single_support = 0, no_contact = 0, contact_switches = 0;
};
// Over max_ticks records (0: all) from record `from` on; false with *error when the file is not
// a tick recording with sensors.
bool CoverageOf(const std::string& recording_path, std::uint64_t from, std::uint64_t max_ticks, Coverage* coverage,
                std::string* error);

struct RecordingCosts {
  std::string name;      // "stand", "push", ...
  std::string source;    // the recording header's source text
  Coverage coverage;
  std::vector<std::uint64_t> tick_index;  // recording tick of each entry
  std::vector<TickCost> ticks;
  std::uint64_t non_ok = 0;  // counted ticks (calls) whose status was not kOk
};

struct ComponentStats {
  std::uint64_t ticks = 0;  // ticks in which the component was marked
  std::uint64_t median = 0, max = 0, max_tick = 0;
};
// Statistics of component k over the given recordings (median: nearest rank, lower middle).
ComponentStats StatsOf(const std::vector<const RecordingCosts*>& recordings, int component);
struct CounterStats {
  bool counted = false;
  int max = 0;
  std::uint64_t max_tick = 0;
};
CounterStats CounterStatsOf(const std::vector<const RecordingCosts*>& recordings, int counter);

// Budget file: one "name max" pair per line ('#' starts a comment); name is a component
// ("tick", "qp_solve", ...) limiting its maximum instructions per tick over all recordings, or a
// counter ("qp_iterations", ...) limiting its worst value.
struct BudgetEntry {
  std::string name;
  std::uint64_t max = 0;
  int line = 0;
};
bool ParseBudget(const std::string& text, std::vector<BudgetEntry>* budget, std::string* error);

// Writes the report (tables of coverage, per-component statistics per recording and overall,
// worst iteration counts), deterministic for the same counts.
void WriteReport(std::FILE* out, const std::string& title, const std::vector<RecordingCosts>& recordings);
// One line per tick and component: "recording tick component instructions" (for repeatability
// checks and plots).
void WritePerTick(std::FILE* out, const std::vector<RecordingCosts>& recordings);

// Checks every budget entry against the statistics; prints "budget: ok|FAIL ..." lines and
// returns the number of failures (an unknown name counts as a failure; a budgeted component
// that was not measured is reported as "not measured", not a failure).
int CheckBudget(std::FILE* out, const std::vector<BudgetEntry>& budget, const std::vector<RecordingCosts>& recordings,
                const std::string& budget_path);

}  // namespace fw::timing
