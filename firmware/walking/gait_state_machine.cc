// gait_state_machine.cc: contact sequencing, touchdown detection and the safety pause.
#include "firmware/walking/gait_state_machine.h"

#include <cmath>

namespace fw::walking {

const char* GaitPhaseName(GaitPhase p) {
  switch (p) {
    case GaitPhase::kStand: return "stand";
    case GaitPhase::kDoubleSupport: return "double_support";
    case GaitPhase::kSwing: return "swing";
    case GaitPhase::kLateSwing: return "late_swing";
    case GaitPhase::kPaused: return "paused";
  }
  return "unknown";
}

Status ValidateGaitConfig(const GaitConfig& c) {
  const bool ok = std::isfinite(c.stable_hold_s) && c.stable_hold_s >= 0.0 && std::isfinite(c.touchdown_fz_N) &&
                  c.touchdown_fz_N > 0.0 && c.touchdown_ticks >= 1 && c.touchdown_ticks <= 1000 &&
                  std::isfinite(c.min_swing_fraction) && c.min_swing_fraction >= 0.0 && c.min_swing_fraction < 1.0 &&
                  std::isfinite(c.on_time_window_s) && c.on_time_window_s >= 0.0 && std::isfinite(c.max_late_s) &&
                  c.max_late_s >= 0.0;
  return ok ? Status::kOk : Status::kInvalidInput;
}

Status GaitStateMachine::Configure(const GaitConfig& config) {
  configured_ = false;
  if (!Ok(ValidateGaitConfig(config))) return Status::kInvalidInput;
  config_ = config;
  configured_ = true;
  Reset();
  return Status::kOk;
}

void GaitStateMachine::Reset(bool reset_counters) {
  phase_ = GaitPhase::kStand;
  stable_ = false;
  armed_ = false;
  contact_run_ = 0;
  actual_touchdown_s_ = actual_liftoff_s_ = -1.0;
  if (reset_counters) counters_ = GaitCounters{};
}

Status GaitStateMachine::Schedule(FootSide swing, double liftoff_s, double touchdown_s) {
  if (!configured_ || swinging() || phase_ == GaitPhase::kPaused) return Status::kNotReady;
  if (!std::isfinite(liftoff_s) || !std::isfinite(touchdown_s) || !(liftoff_s < touchdown_s) ||
      (swing != FootSide::kLeft && swing != FootSide::kRight)) {
    return Status::kInvalidInput;
  }
  swing_ = swing;
  liftoff_s_ = liftoff_s;
  touchdown_s_ = touchdown_s;
  phase_ = GaitPhase::kDoubleSupport;
  return Status::kOk;
}

Status GaitStateMachine::Retime(double touchdown_s) {
  if (!configured_ || phase_ != GaitPhase::kSwing) return Status::kNotReady;
  if (!std::isfinite(touchdown_s) || !(touchdown_s > actual_liftoff_s_)) return Status::kInvalidInput;
  touchdown_s_ = touchdown_s;
  return Status::kOk;
}

void GaitStateMachine::Unschedule() {
  if (phase_ == GaitPhase::kDoubleSupport) phase_ = GaitPhase::kStand;
}

void GaitStateMachine::Resume() {
  if (phase_ == GaitPhase::kPaused) {
    phase_ = GaitPhase::kStand;
    stable_ = false;
  }
}

std::array<bool, 2> GaitStateMachine::contact_plan() const {
  std::array<bool, 2> c{{true, true}};
  if (swinging()) c[static_cast<std::size_t>(SideIndex(swing_))] = false;
  return c;
}

std::uint32_t GaitStateMachine::Update(const GaitInput& in) {
  std::uint32_t events = 0;
  if (!configured_) return events;
  const double t = in.t_s;
  if (in.stable && !stable_) stable_since_s_ = t;
  stable_ = in.stable;
  switch (phase_) {
    case GaitPhase::kStand:
    case GaitPhase::kPaused:
      break;
    case GaitPhase::kDoubleSupport:
      if (t >= liftoff_s_) {
        if (stable_for_s(t) >= config_.stable_hold_s) {
          phase_ = GaitPhase::kSwing;
          actual_liftoff_s_ = t;
          armed_ = false;
          contact_run_ = 0;
          events |= kEventLiftoff;
        } else {
          phase_ = GaitPhase::kPaused;
          ++counters_.pauses;
          events |= kEventPause;
        }
      }
      break;
    case GaitPhase::kSwing:
    case GaitPhase::kLateSwing: {
      const double fz = in.foot_fz_N[static_cast<std::size_t>(SideIndex(swing_))];
      const bool loaded = std::isfinite(fz) && fz >= config_.touchdown_fz_N;
      const double swing_s = touchdown_s_ - liftoff_s_;
      if (!loaded && t >= actual_liftoff_s_ + config_.min_swing_fraction * swing_s) armed_ = true;
      contact_run_ = (armed_ && loaded) ? contact_run_ + 1 : 0;
      if (contact_run_ >= config_.touchdown_ticks) {
        events |= kEventTouchdown;
        if (t < touchdown_s_ - config_.on_time_window_s) {
          events |= kEventEarlyTouchdown;
          ++counters_.early_touchdowns;
        }
      } else if (phase_ == GaitPhase::kSwing && t >= touchdown_s_) {
        phase_ = GaitPhase::kLateSwing;
        events |= kEventLate;
      } else if (phase_ == GaitPhase::kLateSwing && t >= touchdown_s_ + config_.max_late_s) {
        events |= kEventTouchdown | kEventMissed;
        ++counters_.missed_touchdowns;
      }
      if ((events & kEventTouchdown) != 0) {
        ++counters_.steps;
        if (t > touchdown_s_ + config_.on_time_window_s) ++counters_.late_touchdowns;
        actual_touchdown_s_ = t;
        phase_ = GaitPhase::kStand;  // double support; the caller schedules the next step
      }
      break;
    }
  }
  return events;
}

}  // namespace fw::walking
