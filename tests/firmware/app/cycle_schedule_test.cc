// cycle_schedule_test.cc: the absolute-time grid, overruns and skipped periods, wake lateness,
// and the monotonic clock's absolute sleep (never early).
#include "firmware/app/cycle_schedule.h"

#include <gtest/gtest.h>

#include "firmware/app/monotonic_clock.h"

namespace fw::app {
namespace {

constexpr hal::TimeNs kMs = hal::kNsPerMs;

TEST(CycleSchedule, CyclesStartOnTheGridWhateverTheWorkTook) {
  CycleSchedule s;
  s.Start(5 * kMs, kMs);
  EXPECT_EQ(s.current_start(), 5 * kMs);
  EXPECT_EQ(s.Finish(5 * kMs + 300 * hal::kNsPerUs), 6 * kMs);
  EXPECT_EQ(s.Finish(6 * kMs + 999 * hal::kNsPerUs), 7 * kMs);
  EXPECT_EQ(s.Finish(7 * kMs), 8 * kMs);
  EXPECT_EQ(s.stats().cycles, 3u);
  EXPECT_EQ(s.stats().overruns, 0u);
}

TEST(CycleSchedule, AnOverrunSkipsToTheNextGridPointAndIsCounted) {
  CycleSchedule s;
  s.Start(0, kMs);
  // Cycle 0 ends at 3.4 ms: the starts at 1, 2 and 3 ms were missed; the next is 4 ms.
  EXPECT_EQ(s.Finish(3 * kMs + 400 * hal::kNsPerUs), 4 * kMs);
  EXPECT_EQ(s.stats().overruns, 1u);
  EXPECT_EQ(s.stats().skipped_periods, 3u) << "the starts at 1, 2 and 3 ms are dropped";
  EXPECT_EQ(s.stats().max_overrun_ns, 2 * kMs + 400 * hal::kNsPerUs);
  // Ending exactly on the next start is not an overrun.
  EXPECT_EQ(s.Finish(5 * kMs), 5 * kMs);
  EXPECT_EQ(s.stats().overruns, 1u);
  // Just past it is.
  EXPECT_EQ(s.Finish(6 * kMs + 1), 7 * kMs);
  EXPECT_EQ(s.stats().overruns, 2u);
  EXPECT_EQ(s.stats().skipped_periods, 4u) << "and the one at 6 ms";
}

TEST(CycleSchedule, WakeLatenessIsMeasuredAgainstThePlannedStart) {
  CycleSchedule s;
  s.Start(0, kMs);
  s.Finish(100);
  s.Woke(kMs + 600 * hal::kNsPerUs);
  s.Finish(kMs + 700 * hal::kNsPerUs);
  s.Woke(2 * kMs + 200 * hal::kNsPerUs);
  EXPECT_EQ(s.stats().max_wake_late_ns, 600 * hal::kNsPerUs);
  EXPECT_EQ(s.stats().sum_wake_late_ns, 800 * hal::kNsPerUs);
}

TEST(MonotonicClock, SleepsUntilTheDeadlineNeverBefore) {
  MonotonicClock clock;
  const hal::TimeNs t0 = clock.Now();
  EXPECT_GT(t0, 0);
  EXPECT_EQ(clock.SleepUntil(t0 + 2 * kMs), Status::kOk);
  EXPECT_GE(clock.Now(), t0 + 2 * kMs);
  const hal::TimeNs t1 = clock.Now();
  EXPECT_EQ(clock.SleepUntil(t1 - kMs), Status::kOk) << "a past deadline returns at once";
  EXPECT_GE(clock.Now(), t1);
}

}  // namespace
}  // namespace fw::app
