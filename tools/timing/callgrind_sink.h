// callgrind_sink.h: a tick-probe sink that counts the instructions of every component of every
// tick under valgrind's callgrind tool (run with --instr-atstart=no --collect-atstart=no).
//
// Method: collection is on only inside ticks. At every probe boundary (Enter/Leave) the sink
// switches collection off, dumps (CALLGRIND_DUMP_STATS writes the instructions collected since
// the previous dump to <out-file>.<n> and zeroes them), reads that file's total, deletes it,
// adds the segment to every component open at that moment, and switches collection on again.
// Each segment therefore also holds a fixed number of instructions of the marking itself (the
// tail of one boundary and the head of the next); Calibrate() measures that constant on an empty
// mark and Subtract removes it from every segment, so an empty component counts zero. The
// counts are exact and repeat bit for bit for the same binary and inputs.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "firmware/probe/tick_probe.h"

namespace fw::timing {

struct TickCost {
  std::array<std::uint64_t, probe::kNumComponents> ir{};   // instructions, nested included
  std::array<bool, probe::kNumComponents> marked{};
  std::array<int, probe::kNumCounters> counter_max{};      // largest value counted in the tick
  std::array<bool, probe::kNumCounters> counted{};
};

class CallgrindSink final : public probe::Sink {
 public:
  // out_file: the --callgrind-out-file given to valgrind (dumps are out_file.1, .2, ...).
  explicit CallgrindSink(std::string out_file) : out_file_(std::move(out_file)) {}

  // True when running under valgrind (callgrind's requests are no-ops otherwise).
  static bool UnderValgrind();
  // Starts callgrind's instrumentation (once, before the first tick; it flushes its code
  // cache, so it is not done per tick).
  static void StartInstrumentation();
  // Stops it (code then runs uninstrumented, much faster; nothing is counted).
  static void StopInstrumentation();

  // Measures the per-segment marking overhead with an empty kTick mark (median of 16).
  bool Calibrate();
  std::uint64_t overhead_per_segment() const { return overhead_; }

  // Per tick: Begin before the kTick mark opens, the cost after it closed.
  void BeginTick();
  const TickCost& tick() const { return tick_; }
  bool failed() const { return failed_; }
  const std::string& error() const { return error_; }

  void Enter(probe::Component c) override;
  void Leave(probe::Component c) override;
  void Count(probe::Counter c, int value) override;

 private:
  void Boundary();  // collection off, dump, read, attribute, delete
  std::string out_file_;
  std::uint64_t dumps_ = 0;
  std::uint64_t overhead_ = 0;
  bool collecting_ = false;
  bool failed_ = false;
  std::string error_;
  static constexpr int kMaxDepth = 16;
  int depth_ = 0;
  std::array<probe::Component, kMaxDepth> stack_{};
  TickCost tick_;
};

}  // namespace fw::timing
