// bench_mode.cc: per-component wall-time benchmark of the robot's controller over a recording.
#include "firmware/app/bench_mode.h"

#include <time.h>

#include <algorithm>

#include "firmware/app/replay_loop.h"

namespace fw::app {
namespace {

std::uint64_t NowNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}

constexpr int kMaxDepth = 16;  // nesting depth of probe marks handled (deeper marks are ignored)

// Accumulates the wall time of each component within the current tick (nested marks of the
// same component add up; a component's time includes the components nested in it).
class WallTimeSink final : public probe::Sink {
 public:
  void BeginTick() {
    depth_ = 0;
    tick_ns_.fill(0);
    marked_.fill(false);
    counters_.fill(0);
  }
  void Enter(probe::Component c) override {
    if (depth_ < kMaxDepth) {
      stack_[depth_] = c;
      start_ns_[depth_] = NowNs();
    }
    ++depth_;
  }
  void Leave(probe::Component c) override {
    if (depth_ <= 0) return;
    --depth_;
    if (depth_ < kMaxDepth && stack_[depth_] == c) {
      const int k = static_cast<int>(c);
      tick_ns_[k] += NowNs() - start_ns_[depth_];
      marked_[k] = true;
    }
  }
  void Count(probe::Counter c, int value) override {
    const int k = static_cast<int>(c);
    counters_[k] = std::max(counters_[k], value);
  }
  const std::array<std::uint64_t, probe::kNumComponents>& tick_ns() const { return tick_ns_; }
  const std::array<bool, probe::kNumComponents>& marked() const { return marked_; }
  const std::array<int, probe::kNumCounters>& counters() const { return counters_; }

 private:
  int depth_ = 0;
  std::array<probe::Component, kMaxDepth> stack_{};
  std::array<std::uint64_t, kMaxDepth> start_ns_{};
  std::array<std::uint64_t, probe::kNumComponents> tick_ns_{};
  std::array<bool, probe::kNumComponents> marked_{};
  std::array<int, probe::kNumCounters> counters_{};
};

// Static sample storage: per component, the wall time of each counted tick in which it was
// marked (ns, saturated at 2^32 - 1).
struct Samples {
  std::array<std::array<std::uint32_t, kMaxBenchTicks>, probe::kNumComponents> ns;
  std::array<std::size_t, probe::kNumComponents> count;
};
Samples g_samples;
WallTimeSink g_sink;
ReplayLoop g_loop;

// Nearest-rank percentile of the first n sorted values.
std::uint32_t Percentile(const std::uint32_t* sorted, std::size_t n, double p) {
  if (n == 0) return 0;
  std::size_t rank = static_cast<std::size_t>(p * static_cast<double>(n) + 0.999999);
  rank = std::clamp<std::size_t>(rank, 1, n);
  return sorted[rank - 1];
}

}  // namespace

// Collects each counted tick's component times into g_samples and the result.
class BenchHooks final : public ReplayHooks {
 public:
  BenchHooks(BenchResult* result, std::uint64_t* seen, std::uint32_t warmup) : r_(result), seen_(seen), warmup_(warmup) {}
  void BeforeTick(const TickRecord&) override { g_sink.BeginTick(); }
  void AfterTick(const TickRecord& in, Status step, const hal::CommandFrame&) override {
    ++*seen_;
    if (*seen_ <= warmup_ || r_->ticks >= kMaxBenchTicks) return;
    ++r_->ticks;
    if (step != Status::kOk) ++r_->non_ok_steps;
    for (int k = 0; k < probe::kNumComponents; ++k) {
      if (!g_sink.marked()[k]) continue;
      const std::size_t i = g_samples.count[k]++;
      const std::uint64_t ns = g_sink.tick_ns()[k];
      g_samples.ns[k][i] = static_cast<std::uint32_t>(std::min<std::uint64_t>(ns, 0xFFFFFFFFu));
      BenchComponentStats& c = r_->components[k];
      if (i == 0 || ns > c.max_ns) {
        c.max_ns = ns;
        c.max_tick = in.tick;
      }
    }
    for (int k = 0; k < probe::kNumCounters; ++k) r_->counter_max[k] = std::max(r_->counter_max[k], g_sink.counters()[k]);
  }

 private:
  BenchResult* r_;
  std::uint64_t* seen_;
  std::uint32_t warmup_;
};

BenchResult RunBench(controller::Controller* controller, const BenchOptions& options) {
  BenchResult result;
  g_samples.count.fill(0);
  probe::Sink* const previous = controller->probe().sink();
  controller->probe().set_sink(&g_sink);
  std::uint64_t seen = 0;
  BenchHooks hooks(&result, &seen, options.warmup_ticks);
  ReplayOptions replay;
  replay.check_recorded = false;
  for (std::uint32_t pass = 0; pass < std::max<std::uint32_t>(1, options.repeat); ++pass) {
    // Each pass stops early once the sample store is full (max_ticks counts this pass's ticks).
    const std::uint64_t room = kMaxBenchTicks - result.ticks + (seen < options.warmup_ticks ? options.warmup_ticks - seen : 0);
    replay.max_ticks = room;
    const Status s = g_loop.Run(options.recording, nullptr, controller, replay, &hooks);
    if (s != Status::kOk) {
      result.status = s;
      break;
    }
    if (result.ticks >= kMaxBenchTicks) break;
  }
  controller->probe().set_sink(previous);
  if (result.status == Status::kNotReady) result.status = Status::kOk;
  for (int k = 0; k < probe::kNumComponents; ++k) {
    BenchComponentStats& c = result.components[k];
    const std::size_t n = g_samples.count[k];
    c.present = n > 0;
    c.ticks = n;
    if (n == 0) continue;
    std::uint32_t* v = g_samples.ns[k].data();
    std::sort(v, v + n);
    c.p50_ns = Percentile(v, n, 0.50);
    c.p99_ns = Percentile(v, n, 0.99);
  }
  return result;
}

void PrintBenchResult(std::FILE* out, const BenchResult& r) {
  std::fprintf(out, "bench: ticks=%llu non_ok_steps=%llu status=%s\n", static_cast<unsigned long long>(r.ticks),
               static_cast<unsigned long long>(r.non_ok_steps), StatusName(r.status));
  std::fprintf(out, "bench: %-14s %10s %10s %10s %10s %8s\n", "component", "p50_us", "p99_us", "max_us", "max_tick",
               "ticks");
  for (int k = 0; k < probe::kNumComponents; ++k) {
    const BenchComponentStats& c = r.components[k];
    if (!c.present) continue;
    std::fprintf(out, "bench: %-14s %10.2f %10.2f %10.2f %10llu %8llu\n",
                 probe::ComponentName(static_cast<probe::Component>(k)), 1e-3 * static_cast<double>(c.p50_ns),
                 1e-3 * static_cast<double>(c.p99_ns), 1e-3 * static_cast<double>(c.max_ns),
                 static_cast<unsigned long long>(c.max_tick), static_cast<unsigned long long>(c.ticks));
  }
  for (int k = 0; k < probe::kNumCounters; ++k) {
    std::fprintf(out, "bench: max %s=%d\n", probe::CounterName(static_cast<probe::Counter>(k)), r.counter_max[k]);
  }
}

}  // namespace fw::app
