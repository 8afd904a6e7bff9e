// static_state.h: storage for the controller's static state in the named, size-checked link
// section .fw_state (ld/fw_state.ld), one input section per component.
//
// Mechanism: the composition root declares each long-lived object as
//   FW_STATE_SECTION("controller") StaticSlot<Controller> g_controller_slot;
// The attribute puts the slot into the input section .bss.fw_state.<component>. The name is
// ours (not derived from mangled names or -fdata-sections), so it is the same on x86-64 and
// aarch64; its ".bss." prefix makes GCC emit it as NOBITS and reject any non-zero initialiser
// at compile time, which is why the slot is raw zeroed storage and the object is constructed in
// place at start-up (Construct). The linker fragment gathers .bss.fw_state.* after .bss, between
// __fw_state_start and __fw_state_end, with per-component start/end symbols, and fails the link
// when the total exceeds the budget. Components: controller, qp, planner, buffers, config (any
// other name lands in the "other" part).
#pragma once

#include <cstddef>
#include <new>
#include <utility>

#define FW_STATE_SECTION(component) __attribute__((section(".bss.fw_state." component)))

namespace fw::app {

// Zero-initialised, suitably aligned storage for one T, constructed once in place.
template <class T>
class StaticSlot {
 public:
  // Constructs the object (once; later calls return the existing one).
  template <class... Args>
  T& Construct(Args&&... args) {
    if (!constructed_) {
      ::new (static_cast<void*>(storage_)) T(std::forward<Args>(args)...);
      constructed_ = true;
    }
    return get();
  }
  // The object; only valid after Construct.
  T& get() { return *std::launder(reinterpret_cast<T*>(storage_)); }
  const T& get() const { return *std::launder(reinterpret_cast<const T*>(storage_)); }
  bool constructed() const { return constructed_; }
  static constexpr std::size_t kBytes = sizeof(T);

 private:
  alignas(T) unsigned char storage_[sizeof(T)];
  bool constructed_;
};

}  // namespace fw::app
