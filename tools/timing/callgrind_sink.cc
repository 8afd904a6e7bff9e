// callgrind_sink.cc: per-component instruction counts from callgrind dumps at probe boundaries.
#include "tools/timing/callgrind_sink.h"

#include <valgrind/callgrind.h>
#include <valgrind/valgrind.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "tools/timing/callgrind_dump.h"

namespace fw::timing {

bool CallgrindSink::UnderValgrind() { return RUNNING_ON_VALGRIND != 0; }

void CallgrindSink::StartInstrumentation() { CALLGRIND_START_INSTRUMENTATION; }

void CallgrindSink::StopInstrumentation() { CALLGRIND_STOP_INSTRUMENTATION; }

void CallgrindSink::BeginTick() {
  tick_ = TickCost{};
  depth_ = 0;
}

// Kept out of line so that every boundary executes the same instructions between the
// collection switches (the calibrated constant).
__attribute__((noinline)) void CallgrindSink::Boundary() {
  if (collecting_) {
    CALLGRIND_TOGGLE_COLLECT;
    collecting_ = false;
  }
  CALLGRIND_DUMP_STATS;
  ++dumps_;
  const std::string path = out_file_ + "." + std::to_string(dumps_);
  std::uint64_t ir = 0;
  if (!ReadCallgrindTotal(path, &ir)) {
    if (!failed_) error_ = "cannot read the callgrind dump " + path + " (run under valgrind --tool=callgrind?)";
    failed_ = true;
  }
  std::remove(path.c_str());
  const std::uint64_t net = ir > overhead_ ? ir - overhead_ : 0;
  for (int d = 0; d < std::min(depth_, kMaxDepth); ++d) tick_.ir[static_cast<int>(stack_[d])] += net;
}

void CallgrindSink::Enter(probe::Component c) {
  Boundary();
  if (depth_ < kMaxDepth) {
    stack_[depth_] = c;
    tick_.marked[static_cast<int>(c)] = true;
  }
  ++depth_;
  collecting_ = true;
  CALLGRIND_TOGGLE_COLLECT;
}

void CallgrindSink::Leave(probe::Component c) {
  Boundary();
  if (depth_ > 0) --depth_;
  static_cast<void>(c);  // the stack, not the argument, says what is left
  if (depth_ > 0) {
    collecting_ = true;
    CALLGRIND_TOGGLE_COLLECT;
  }
}

void CallgrindSink::Count(probe::Counter c, int value) {
  const int k = static_cast<int>(c);
  tick_.counter_max[k] = tick_.counted[k] ? std::max(tick_.counter_max[k], value) : value;
  tick_.counted[k] = true;
}

bool CallgrindSink::Calibrate() {
  overhead_ = 0;
  std::vector<std::uint64_t> costs;
  probe::Probe probe;
  probe.set_sink(this);
  for (int i = 0; i < 16; ++i) {
    BeginTick();
    {
      const probe::Scope mark(probe, probe::Component::kTick);
    }
    costs.push_back(tick_.ir[static_cast<int>(probe::Component::kTick)]);
  }
  std::sort(costs.begin(), costs.end());
  overhead_ = costs[costs.size() / 2];
  BeginTick();
  return !failed_;
}

}  // namespace fw::timing
