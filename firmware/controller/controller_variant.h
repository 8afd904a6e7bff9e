// controller_variant.h: the one configuration path of the controller: a small variant (what a
// simulation scenario, fw-robot or a recording picks) -> the full ControllerConfig.
//
// The variant's text form is stored in tick recordings (firmware/app/tick_record.h) so that a
// replay, fw-timing and fw-robot --bench configure the controller exactly as the recording run
// did. Text form: space-separated key=value, any subset, e.g.
//   "task=stand balance=on fcomp=on gravity=9.81"
// keys: task (stand | shift_left | squat | stand_on_left), balance (on | off), fcomp (on | off),
// gravity (m/s^2, >= 0, written with as many digits as it takes to read back the same double),
// behaviour (stand | manipulate: the whole-body behaviour after the hand-over; written only when
// it is not stand, so stand recordings keep their header), walk (m/s, >= 0, the same digits
// rule; written only for a walking variant, which it makes BehaviourKind::kWalk), recovery
// (on | off: recovery steps while standing, firmware/walking/recovery_step.h; written only when on).
// "" gives the defaults.
#pragma once

#include <cstddef>

#include "firmware/behaviour/standing_balance.h"
#include "firmware/controller/controller.h"
#include "hal/status.h"

namespace fw::controller {

struct ControllerVariant {
  behaviour::BalanceTask task = behaviour::BalanceTask::kStand;
  // false: the hold posture for ever (start-up mode; what fw-robot runs by default). true:
  // whole-body balance after the start-up hold.
  bool balance_enabled = false;
  bool force_compensation = true;  // CoM offset / external force compensation (thesis 3.7)
  double gravity_mps2 = 0.0;       // > 0: the estimator's gravity; 0: the default (9.81)
  BehaviourKind behaviour = BehaviourKind::kStand;  // ControllerConfig::behaviour
  // >= 0: BehaviourKind::kWalk (firmware/walking/) with its tuning, commanded to walk forward at
  // this speed (m/s, default step time) in the first tick of whole-body control, as `sim
  // --scenario walk --walk-speed V` does. < 0: the standing balance (task).
  double walk_speed_mps = -1.0;
  // Standing (BehaviourKind::kStand): a push the standing balance cannot absorb in place hands
  // over to the walking behaviour for recovery steps (ControllerConfig::recovery).
  bool recovery = false;
};

// kOk; kParseError for an unknown key, a malformed value or more than 64 fields (then *variant
// is unchanged).
Status ParseControllerVariant(const char* text, ControllerVariant* variant);
// Writes the text form (always NUL-terminated, truncated to n - 1 characters). false when it
// was truncated (e.g. a gravity of 17 significant digits does not fit a recording header's 64
// bytes together with the longest task name).
bool FormatControllerVariant(const ControllerVariant& variant, char* out, std::size_t n);

// The defaults of every part for fw::RobotModel with the variant applied. kOk, or the status of
// the first part whose defaults cannot be made (e.g. kCapacityExceeded for a robot above the
// firmware's capacity); *config is then unchanged.
Status MakeControllerConfig(const ControllerVariant& variant, ControllerConfig* config);

}  // namespace fw::controller
