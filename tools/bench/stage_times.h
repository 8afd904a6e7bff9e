// stage_times.h: wall-clock timing at the marks of the controller's probe, for the closed-loop
// controller benchmarks (wbc_bench.cc, manipulation_bench.cc): per-component times of one tick,
// the thread's CPU time, and a series with its median and worst.
#pragma once

#include <time.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <vector>

#include "firmware/probe/tick_probe.h"

namespace fw::bench {

using Clock = std::chrono::steady_clock;

inline double Us(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

// Wall time of each component in the current tick (summed over its marks, inclusive of the marks
// nested in it).
class StageTimes final : public probe::Sink {
 public:
  void BeginTick() {
    total_.fill(Clock::duration::zero());
    seen_.fill(false);
  }
  void Enter(probe::Component c) override { start_[static_cast<std::size_t>(c)] = Clock::now(); }
  void Leave(probe::Component c) override {
    const std::size_t k = static_cast<std::size_t>(c);
    total_[k] += Clock::now() - start_[k];
    seen_[k] = true;
  }
  void Count(probe::Counter, int) override {}
  bool seen(probe::Component c) const { return seen_[static_cast<std::size_t>(c)]; }
  double us(probe::Component c) const { return Us(total_[static_cast<std::size_t>(c)]); }

 private:
  std::array<Clock::time_point, probe::kNumComponents> start_{};
  std::array<Clock::duration, probe::kNumComponents> total_{};
  std::array<bool, probe::kNumComponents> seen_{};
};

// CPU time of this thread, us (excludes time the shared machine gave to other processes).
inline double ThreadCpuUs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
}

struct Series {
  std::vector<double> v;
  void Add(double x) { v.push_back(x); }
  double Median() const {
    if (v.empty()) return 0.0;
    std::vector<double> c = v;
    std::nth_element(c.begin(), c.begin() + static_cast<long>(c.size() / 2), c.end());
    return c[c.size() / 2];
  }
  double Worst() const { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }
};

}  // namespace fw::bench
