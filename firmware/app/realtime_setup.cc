// realtime_setup.cc: memory locking, stack prefault, timer slack, SCHED_FIFO, CPU affinity.
#include "firmware/app/realtime_setup.h"

#include <alloca.h>
#include <errno.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace fw::app {
namespace {

RtStepResult& NewStep(RtReport* r, const char* name, bool attempted) {
  RtStepResult& s = r->steps[r->count < RtReport::kMaxSteps ? r->count++ : RtReport::kMaxSteps - 1];
  s = RtStepResult{};
  s.step = name;
  s.attempted = attempted;
  return s;
}

void Detail(RtStepResult* s, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
void Detail(RtStepResult* s, const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(s->detail.data(), s->detail.size(), fmt, args);
  va_end(args);
}

const char* ErrName(int err) {
  switch (err) {
    case EPERM: return "EPERM";
    case ENOMEM: return "ENOMEM";
    case EINVAL: return "EINVAL";
    case EAGAIN: return "EAGAIN";
    case ESRCH: return "ESRCH";
    default: return "errno";
  }
}

// Touches `kib` KiB of stack below this frame, one write per 4 KiB page, so the pages exist
// (and, after mlockall, stay resident) before the loop needs them.
__attribute__((noinline)) void TouchStack(std::size_t kib) {
  constexpr std::size_t kPage = 4096;
  volatile char* p = static_cast<volatile char*>(alloca(kib * 1024));
  for (std::size_t off = 0; off < kib * 1024; off += kPage) p[off] = 0;
}

}  // namespace

bool RtReport::all_ok() const {
  for (std::size_t i = 0; i < count; ++i) {
    if (steps[i].attempted && !steps[i].ok) return false;
  }
  return true;
}

RtReport ApplyRealtimeSetup(const RtConfig& config) {
  RtReport report;

  RtStepResult& lock = NewStep(&report, "mlockall", config.lock_memory);
  if (config.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      lock.ok = true;
      Detail(&lock, "current and future pages locked");
    } else {
      lock.err = errno;
      rlimit lim{};
      getrlimit(RLIMIT_MEMLOCK, &lim);
      Detail(&lock, "%s: %s (RLIMIT_MEMLOCK %llu KiB; needs CAP_IPC_LOCK or a larger limit)", ErrName(lock.err),
             std::strerror(lock.err), static_cast<unsigned long long>(lim.rlim_cur / 1024));
    }
  } else {
    Detail(&lock, "not requested (lock_memory=no)");
  }

  const std::size_t kib = config.prefault_stack_kib;
  RtStepResult& stack = NewStep(&report, "prefault_stack", kib > 0);
  if (kib > 0) {
    rlimit lim{};
    getrlimit(RLIMIT_STACK, &lim);
    // Keep a margin of 64 KiB below the limit for the frames already in use.
    if (lim.rlim_cur != RLIM_INFINITY && kib * 1024 + 64 * 1024 > lim.rlim_cur) {
      stack.err = ENOMEM;
      Detail(&stack, "%zu KiB exceeds RLIMIT_STACK %llu KiB", kib, static_cast<unsigned long long>(lim.rlim_cur / 1024));
    } else {
      TouchStack(kib);
      stack.ok = true;
      Detail(&stack, "%zu KiB touched", kib);
    }
  } else {
    Detail(&stack, "not requested (prefault_stack_kib=0)");
  }

  RtStepResult& slack = NewStep(&report, "timer_slack", true);
  if (prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL) == 0) {
    slack.ok = true;
    Detail(&slack, "1 ns");
  } else {
    slack.err = errno;
    Detail(&slack, "%s: %s", ErrName(slack.err), std::strerror(slack.err));
  }

  RtStepResult& fifo = NewStep(&report, "sched_fifo", config.priority > 0);
  if (config.priority > 0) {
    sched_param param{};
    param.sched_priority = config.priority;
    if (sched_setscheduler(0, SCHED_FIFO, &param) == 0) {
      fifo.ok = true;
      Detail(&fifo, "priority %d", config.priority);
    } else {
      fifo.err = errno;
      rlimit lim{};
      getrlimit(RLIMIT_RTPRIO, &lim);
      Detail(&fifo, "%s: %s (RLIMIT_RTPRIO %llu; needs CAP_SYS_NICE or rtprio >= %d)", ErrName(fifo.err),
             std::strerror(fifo.err), static_cast<unsigned long long>(lim.rlim_cur), config.priority);
    }
  } else {
    Detail(&fifo, "not requested (priority=0)");
  }

  RtStepResult& cpu = NewStep(&report, "cpu_affinity", config.cpu >= 0);
  if (config.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<std::size_t>(config.cpu), &set);
    if (sched_setaffinity(0, sizeof(set), &set) == 0) {
      cpu.ok = true;
      Detail(&cpu, "pinned to CPU %d", config.cpu);
    } else {
      cpu.err = errno;
      Detail(&cpu, "%s: %s (CPU %d of %d online)", ErrName(cpu.err), std::strerror(cpu.err), config.cpu,
             static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)));
    }
  } else {
    Detail(&cpu, "not requested (cpu=-1)");
  }
  return report;
}

void PrintRtReport(const RtReport& report) {
  for (std::size_t i = 0; i < report.count; ++i) {
    const RtStepResult& s = report.steps[i];
    const char* verdict = !s.attempted ? "skipped" : (s.ok ? "ok" : "not possible");
    std::fprintf(stderr, "rt: %s: %s: %s\n", s.step, verdict, s.detail.data());
  }
}

}  // namespace fw::app
