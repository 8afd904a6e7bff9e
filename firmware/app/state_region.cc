// state_region.cc: bounds of the .fw_state section from the linker symbols, prefault and lock.
#include "firmware/app/state_region.h"

#include <errno.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>

// Defined by ld/fw_state.ld; weak so that programs linked without the fragment see null.
extern "C" {
extern unsigned char __fw_state_start[] __attribute__((weak));
extern unsigned char __fw_state_end[] __attribute__((weak));
extern unsigned char __fw_state_used_end[] __attribute__((weak));
extern unsigned char __fw_state_controller_start[] __attribute__((weak));
extern unsigned char __fw_state_controller_end[] __attribute__((weak));
extern unsigned char __fw_state_qp_start[] __attribute__((weak));
extern unsigned char __fw_state_qp_end[] __attribute__((weak));
extern unsigned char __fw_state_planner_start[] __attribute__((weak));
extern unsigned char __fw_state_planner_end[] __attribute__((weak));
extern unsigned char __fw_state_buffers_start[] __attribute__((weak));
extern unsigned char __fw_state_buffers_end[] __attribute__((weak));
extern unsigned char __fw_state_config_start[] __attribute__((weak));
extern unsigned char __fw_state_config_end[] __attribute__((weak));
extern unsigned char __fw_state_other_start[] __attribute__((weak));
extern unsigned char __fw_state_other_end[] __attribute__((weak));
}

namespace fw::app {
namespace {

std::size_t Span(const unsigned char* a, const unsigned char* b) {
  return a != nullptr && b != nullptr && b > a ? static_cast<std::size_t>(b - a) : 0;
}

}  // namespace

StateRegion ControllerStateRegion() {
  StateRegion r;
  if (__fw_state_start == nullptr || __fw_state_end == nullptr) return r;
  r.begin = __fw_state_start;
  r.end = __fw_state_end;
  r.used_bytes = Span(__fw_state_start, __fw_state_used_end);
  r.parts = {{{"controller", Span(__fw_state_controller_start, __fw_state_controller_end)},
              {"qp", Span(__fw_state_qp_start, __fw_state_qp_end)},
              {"planner", Span(__fw_state_planner_start, __fw_state_planner_end)},
              {"buffers", Span(__fw_state_buffers_start, __fw_state_buffers_end)},
              {"config", Span(__fw_state_config_start, __fw_state_config_end)},
              {"other", Span(__fw_state_other_start, __fw_state_other_end)}}};
  return r;
}

RtStepResult PrefaultAndLockState(bool lock) {
  RtStepResult s;
  s.step = "lock_state";
  s.attempted = true;
  const StateRegion r = ControllerStateRegion();
  if (!r.present()) {
    s.attempted = false;
    std::snprintf(s.detail.data(), s.detail.size(), "no .fw_state section (linked without ld/fw_state.ld)");
    return s;
  }
  const long page = sysconf(_SC_PAGESIZE);
  const std::size_t step = page > 0 ? static_cast<std::size_t>(page) : 4096;
  for (std::size_t off = 0; off < r.bytes(); off += step) {
    volatile unsigned char* p = r.begin + off;
    *p = *p;
  }
  if (!lock) {
    s.ok = true;
    std::snprintf(s.detail.data(), s.detail.size(), "%zu KiB prefaulted (not locked: lock_memory=no)", r.bytes() / 1024);
    return s;
  }
  if (mlock(r.begin, r.bytes()) == 0) {
    s.ok = true;
    std::snprintf(s.detail.data(), s.detail.size(), "%zu KiB at %p prefaulted and locked (%zu bytes in use)",
                  r.bytes() / 1024, static_cast<void*>(r.begin), r.used_bytes);
  } else {
    s.err = errno;
    std::snprintf(s.detail.data(), s.detail.size(), "%zu KiB prefaulted; mlock: %s", r.bytes() / 1024,
                  std::strerror(s.err));
  }
  return s;
}

}  // namespace fw::app
