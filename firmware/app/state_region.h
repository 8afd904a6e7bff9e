// state_region.h: the link section holding the controller's static state (ld/fw_state.ld):
// its bounds, its parts by component, and prefault + lock of exactly that region.
#pragma once

#include <array>
#include <cstddef>

#include "firmware/app/realtime_setup.h"

namespace fw::app {

struct StatePart {
  const char* component = "";
  std::size_t bytes = 0;
};

struct StateRegion {
  unsigned char* begin = nullptr;  // page aligned
  unsigned char* end = nullptr;    // page aligned (the section is padded to a page boundary)
  std::size_t used_bytes = 0;      // up to the last object (what the link-time budget limits)
  static constexpr std::size_t kNumParts = 6;
  std::array<StatePart, kNumParts> parts{};  // controller, qp, planner, buffers, config, other
  bool present() const { return begin != nullptr && end > begin; }
  std::size_t bytes() const { return present() ? static_cast<std::size_t>(end - begin) : 0; }
};

// The region of this program (empty when it was linked without ld/fw_state.ld).
StateRegion ControllerStateRegion();

// Writes every page of the region (each byte keeps its value; the first write to a .bss page
// makes it private and resident), then mlock()s exactly [begin, end). The result is reported
// as step "lock_state". lock = false prefaults only.
RtStepResult PrefaultAndLockState(bool lock);

}  // namespace fw::app
