// contact_state.cc: contact-state names and the hysteresis foot-contact detector.
#include "firmware/estimation/contact_state.h"

#include <cmath>

namespace fw::estimation {

const char* ContactStateName(ContactState s) {
  switch (s) {
    case ContactState::kNone: return "none";
    case ContactState::kLeft: return "left";
    case ContactState::kRight: return "right";
    case ContactState::kDouble: return "double";
  }
  return "unknown";
}

ContactState ContactDetector::Update(const std::array<hal::WrenchMeasurement, hal::kNumFeet>& wrenches) {
  for (std::size_t f = 0; f < hal::kNumFeet; ++f) {
    const hal::WrenchMeasurement& w = wrenches[f];
    const double fz = w.force_N[2];
    if (!w.freshness.valid || !std::isfinite(fz)) continue;
    if (in_contact_[f]) {
      if (fz < thresholds_.off_N) in_contact_[f] = false;
    } else {
      if (fz > thresholds_.on_N) in_contact_[f] = true;
    }
  }
  return state();
}

}  // namespace fw::estimation
