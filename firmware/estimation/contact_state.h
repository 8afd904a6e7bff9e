// contact_state.h: which feet are in contact (the three contact states of the pelvis filter,
// thesis 3.2, plus flight) and the foot-force detector with hysteresis that decides it.
#pragma once

#include <array>
#include <cstdint>

#include "hal/robot_io_limits.h"
#include "hal/sensor_frame.h"

namespace fw::estimation {

// Bit 0 = left foot (hal::kLeftFoot), bit 1 = right foot (hal::kRightFoot).
enum class ContactState : std::uint8_t { kNone = 0, kLeft = 1, kRight = 2, kDouble = 3 };

inline constexpr bool InContact(ContactState s, std::size_t foot) {
  return (static_cast<unsigned>(s) >> foot) & 1u;
}
inline constexpr ContactState MakeContactState(bool left, bool right) {
  return static_cast<ContactState>((left ? 1u : 0u) | (right ? 2u : 0u));
}
const char* ContactStateName(ContactState s);  // "none", "left", "right", "double"

// Thresholds on the normal force of each sole (sole-frame z component of the measured wrench,
// N, positive when the ground pushes the foot up). A foot enters contact when fz rises above
// on_N and leaves when it falls below off_N (off_N < on_N: hysteresis, so sensor noise around
// one threshold does not chatter the contact state and the Kalman gain with it).
struct ContactThresholds {
  double on_N = 150.0;
  double off_N = 50.0;
};

// Per-foot hysteresis detector. A foot whose sensor is not valid or reports a non-finite force
// keeps its previous state (flagged by the caller); both feet start out of contact.
class ContactDetector {
 public:
  void Configure(const ContactThresholds& t) { thresholds_ = t; }
  void Reset() { in_contact_ = {false, false}; }
  // Updates from the feet's wrenches; returns the new contact state.
  ContactState Update(const std::array<hal::WrenchMeasurement, hal::kNumFeet>& wrenches);
  ContactState state() const { return MakeContactState(in_contact_[0], in_contact_[1]); }

 private:
  ContactThresholds thresholds_;
  std::array<bool, hal::kNumFeet> in_contact_{false, false};
};

}  // namespace fw::estimation
