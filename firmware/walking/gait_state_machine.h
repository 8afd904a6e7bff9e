// gait_state_machine.h: the contact sequence of the walking controller (thesis 4.2.1): double
// support until a planned liftoff, single support with a swing foot until touchdown is detected
// from the foot force/torque sensors, and the safety pause.
//
// Rules, per tick (Update):
//  - Stability (the caller's verdict: small estimated external force, CoM tracking and both feet
//    loaded, thesis 4.2.1 / 4.2.4) must have held for stable_hold_s when the planned liftoff time
//    comes; then the swing starts (event kLiftoff). Otherwise the step is cancelled and the
//    machine pauses in double support (event kPause; counted): the caller brings the robot to a
//    stand and calls Resume once it is stable again.
//  - In the swing, touchdown is the swing foot's normal force above touchdown_fz_N for
//    touchdown_ticks ticks in a row, accepted once the detector is armed: the force has been
//    below the threshold since liftoff and min_swing_fraction of the swing has passed (the
//    unloading foot does not count as landing). Before the planned touchdown time minus
//    on_time_window_s it is an early touchdown (event kEarlyTouchdown too), after the planned
//    time plus on_time_window_s a late one (counted).
//  - At the planned touchdown time without contact the swing becomes late (kLateSwing, event
//    kLate; the caller drives the foot down, thesis 4.2.1); max_late_s after it the touchdown is
//    declared missed (event kMissed; counted) and double support assumed.
#pragma once

#include <array>
#include <cstdint>

#include "hal/status.h"
#include "firmware/walking/foot_pose.h"

namespace fw::walking {

enum class GaitPhase : std::uint8_t {
  kStand = 0,       // double support, no step scheduled
  kDoubleSupport,   // double support, a step scheduled (weight transfer)
  kSwing,           // single support, swing foot in the air
  kLateSwing,       // single support past the planned touchdown: pushing the foot down
  kPaused,          // safety pause: double support, waiting for Resume
};
const char* GaitPhaseName(GaitPhase p);

enum GaitEvent : std::uint32_t {
  kEventLiftoff = 1u << 0,
  kEventTouchdown = 1u << 1,
  kEventEarlyTouchdown = 1u << 2,
  kEventLate = 1u << 3,
  kEventMissed = 1u << 4,
  kEventPause = 1u << 5,
};

struct GaitConfig {
  double stable_hold_s = 0.05;      // stability must hold this long before liftoff
  double touchdown_fz_N = 150.0;    // swing foot normal force that counts as contact
  int touchdown_ticks = 3;          // ... for this many ticks in a row
  double min_swing_fraction = 0.5;  // detector armed after this fraction of the swing
  double on_time_window_s = 0.02;   // earlier than planned by more than this: early touchdown
  double max_late_s = 0.3;          // late beyond this: touchdown declared missed
};
Status ValidateGaitConfig(const GaitConfig& c);

struct GaitInput {
  double t_s = 0.0;
  std::array<double, 2> foot_fz_N{};  // measured normal force per sole (left, right), N
  bool stable = true;
};

struct GaitCounters {
  std::uint32_t steps = 0;            // touchdowns (early, on time, late or missed)
  std::uint32_t early_touchdowns = 0;
  std::uint32_t late_touchdowns = 0;  // touchdowns later than planned + on_time_window_s
  std::uint32_t missed_touchdowns = 0;
  std::uint32_t pauses = 0;
};

class GaitStateMachine {
 public:
  Status Configure(const GaitConfig& config);
  // kStand, counters kept unless reset_counters.
  void Reset(bool reset_counters = true);

  // Schedules the next step from kStand or kDoubleSupport: the swing side and its planned liftoff
  // and touchdown times (liftoff < touchdown). kOk; kInvalidInput (bad times or side);
  // kNotReady (unconfigured, swinging or paused).
  Status Schedule(FootSide swing, double liftoff_s, double touchdown_s);
  // Step timing (thesis 6.1.1): moves the planned touchdown of the swing in progress (kSwing
  // only) to touchdown_s > liftoff; the single support then ends there (late swing after it, the
  // detector armed at min_swing_fraction of the new swing). kOk; kNotReady (not in kSwing);
  // kInvalidInput (non-finite or not after the liftoff), nothing changes.
  Status Retime(double touchdown_s);
  // Drops a scheduled step (kDoubleSupport -> kStand); nothing else changes.
  void Unschedule();
  // kPaused -> kStand.
  void Resume();

  // One tick; returns the GaitEvent bits that happened. Non-finite forces count as no force.
  std::uint32_t Update(const GaitInput& in);

  GaitPhase phase() const { return phase_; }
  bool swinging() const { return phase_ == GaitPhase::kSwing || phase_ == GaitPhase::kLateSwing; }
  FootSide swing_side() const { return swing_; }
  double liftoff_s() const { return liftoff_s_; }
  double touchdown_s() const { return touchdown_s_; }
  // Time of the last actual touchdown / liftoff event (-1 before any).
  double actual_touchdown_s() const { return actual_touchdown_s_; }
  double actual_liftoff_s() const { return actual_liftoff_s_; }
  // Feet planned to carry weight now (left, right).
  std::array<bool, 2> contact_plan() const;
  // How long stability has held without a break (s), 0 when not stable.
  double stable_for_s(double t_s) const { return stable_ ? t_s - stable_since_s_ : 0.0; }
  const GaitCounters& counters() const { return counters_; }

 private:
  GaitConfig config_;
  bool configured_ = false;
  GaitPhase phase_ = GaitPhase::kStand;
  FootSide swing_ = FootSide::kLeft;
  double liftoff_s_ = 0.0, touchdown_s_ = 0.0;
  double actual_touchdown_s_ = -1.0, actual_liftoff_s_ = -1.0;
  bool stable_ = false;
  double stable_since_s_ = 0.0;
  bool armed_ = false;
  int contact_run_ = 0;
  GaitCounters counters_;
};

}  // namespace fw::walking
