// realtime_setup_test.cc: every real-time step reports what it did or why not, and steps that
// are not asked for are skipped (results depend on the machine's privileges; the report must
// be consistent either way).
#include "firmware/app/realtime_setup.h"

#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <string>

namespace fw::app {
namespace {

TEST(RealtimeSetup, StepsNotRequestedAreSkippedAndSaySo) {
  RtConfig c;
  c.lock_memory = false;
  c.priority = 0;
  c.cpu = -1;
  c.prefault_stack_kib = 0;
  const RtReport r = ApplyRealtimeSetup(c);
  ASSERT_EQ(r.count, 5u);
  const char* names[] = {"mlockall", "prefault_stack", "timer_slack", "sched_fifo", "cpu_affinity"};
  for (std::size_t i = 0; i < r.count; ++i) {
    EXPECT_STREQ(r.steps[i].step, names[i]);
    if (i == 2) continue;  // the timer slack is always set
    EXPECT_FALSE(r.steps[i].attempted) << names[i];
    EXPECT_NE(std::string(r.steps[i].detail.data()).find("not requested"), std::string::npos) << names[i];
  }
  EXPECT_TRUE(r.steps[2].ok) << r.steps[2].detail.data();
  EXPECT_TRUE(r.all_ok());
  EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER) << "nothing was changed";
}

TEST(RealtimeSetup, EachRequestedStepEitherSucceedsOrGivesTheErrno) {
  RtConfig c;
  c.lock_memory = true;
  c.prefault_stack_kib = 128;
  c.priority = 10;
  c.cpu = 0;
  const RtReport r = ApplyRealtimeSetup(c);
  for (std::size_t i = 0; i < r.count; ++i) {
    const RtStepResult& s = r.steps[i];
    EXPECT_TRUE(s.attempted) << s.step;
    EXPECT_EQ(s.ok, s.err == 0) << s.step << ": " << s.detail.data();
    EXPECT_GT(std::string(s.detail.data()).size(), 0u) << s.step;
  }
  if (r.steps[3].ok) {
    EXPECT_EQ(sched_getscheduler(0), SCHED_FIFO);
    sched_param p{};
    sched_setscheduler(0, SCHED_OTHER, &p);  // leave the test process as it was
  }
  munlockall();
  cpu_set_t all;
  CPU_ZERO(&all);
  for (int k = 0; k < CPU_SETSIZE; ++k) CPU_SET(k, &all);
  sched_setaffinity(0, sizeof(all), &all);
}

TEST(RealtimeSetup, AStackPrefaultBeyondTheLimitIsRefusedNotAttempted) {
  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_STACK, &saved), 0);
  rlimit two_mib = saved;
  two_mib.rlim_cur = 2u << 20;  // lower the soft limit for this test (always allowed)
  ASSERT_EQ(setrlimit(RLIMIT_STACK, &two_mib), 0);
  rlimit now{};
  getrlimit(RLIMIT_STACK, &now);
  if (now.rlim_cur != two_mib.rlim_cur) {
    setrlimit(RLIMIT_STACK, &saved);
    GTEST_SKIP() << "RLIMIT_STACK cannot be lowered here (qemu-user keeps the host's stack limit)";
  }
  RtConfig c;
  c.lock_memory = false;
  c.priority = 0;
  c.prefault_stack_kib = 2048;  // 2 MiB plus the frames in use would not fit
  const RtReport r = ApplyRealtimeSetup(c);
  setrlimit(RLIMIT_STACK, &saved);
  EXPECT_TRUE(r.steps[1].attempted);
  EXPECT_FALSE(r.steps[1].ok);
  EXPECT_NE(std::string(r.steps[1].detail.data()).find("exceeds RLIMIT_STACK 2048 KiB"), std::string::npos)
      << r.steps[1].detail.data();
  EXPECT_FALSE(r.all_ok());
}

}  // namespace
}  // namespace fw::app
