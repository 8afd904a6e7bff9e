// controller_variant.cc: the controller variant's text form and its configuration.
#include "firmware/controller/controller_variant.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <system_error>

namespace fw::controller {
namespace {

bool Is(const char* s, std::size_t n, const char* word) { return std::strlen(word) == n && std::strncmp(s, word, n) == 0; }

bool ParseOnOff(const char* s, std::size_t n, bool* out) {
  if (Is(s, n, "on")) {
    *out = true;
    return true;
  }
  if (Is(s, n, "off")) {
    *out = false;
    return true;
  }
  return false;
}

}  // namespace

Status ParseControllerVariant(const char* text, ControllerVariant* variant) {
  ControllerVariant v;
  const char* p = text == nullptr ? "" : text;
  for (int guard = 0; guard < 64; ++guard) {  // at most 64 fields
    while (*p == ' ') ++p;
    if (*p == '\0') {
      *variant = v;
      return Status::kOk;
    }
    const char* key = p;
    while (*p != '\0' && *p != ' ' && *p != '=') ++p;
    if (*p != '=') return Status::kParseError;
    const std::size_t key_n = static_cast<std::size_t>(p - key);
    const char* val = ++p;
    while (*p != '\0' && *p != ' ') ++p;
    const std::size_t val_n = static_cast<std::size_t>(p - val);
    if (Is(key, key_n, "task")) {
      bool found = false;
      for (behaviour::BalanceTask t : {behaviour::BalanceTask::kStand, behaviour::BalanceTask::kShiftLeft,
                                       behaviour::BalanceTask::kSquat, behaviour::BalanceTask::kStandOnLeft}) {
        if (Is(val, val_n, behaviour::BalanceTaskName(t))) {
          v.task = t;
          found = true;
        }
      }
      if (!found) return Status::kParseError;
    } else if (Is(key, key_n, "balance")) {
      if (!ParseOnOff(val, val_n, &v.balance_enabled)) return Status::kParseError;
    } else if (Is(key, key_n, "fcomp")) {
      if (!ParseOnOff(val, val_n, &v.force_compensation)) return Status::kParseError;
    } else if (Is(key, key_n, "gravity")) {
      double g = 0.0;
      const std::from_chars_result r = std::from_chars(val, val + val_n, g);
      if (val_n == 0 || r.ec != std::errc() || r.ptr != val + val_n || !std::isfinite(g) || g < 0.0) {
        return Status::kParseError;
      }
      v.gravity_mps2 = g;
    } else if (Is(key, key_n, "behaviour")) {
      bool found = false;
      for (BehaviourKind b : {BehaviourKind::kStand, BehaviourKind::kManipulate}) {
        if (Is(val, val_n, BehaviourKindName(b))) {
          v.behaviour = b;
          found = true;
        }
      }
      if (!found) return Status::kParseError;
    } else if (Is(key, key_n, "recovery")) {
      if (!ParseOnOff(val, val_n, &v.recovery)) return Status::kParseError;
    } else if (Is(key, key_n, "walk")) {
      double w = 0.0;
      const std::from_chars_result r = std::from_chars(val, val + val_n, w);
      if (val_n == 0 || r.ec != std::errc() || r.ptr != val + val_n || !std::isfinite(w) || w < 0.0) {
        return Status::kParseError;
      }
      v.walk_speed_mps = w;
    } else {
      return Status::kParseError;
    }
  }
  return Status::kParseError;
}

bool FormatControllerVariant(const ControllerVariant& v, char* out, std::size_t n) {
  if (n == 0) return false;
  // The shortest decimal that reads back as the same double.
  char g[32] = {};
  const std::to_chars_result r = std::to_chars(g, g + sizeof(g) - 1, v.gravity_mps2);
  if (r.ec != std::errc()) return false;
  char w[32] = {};
  const bool walking = v.walk_speed_mps >= 0.0;
  if (walking) {
    const std::to_chars_result rw = std::to_chars(w, w + sizeof(w) - 1, v.walk_speed_mps);
    if (rw.ec != std::errc()) return false;
  }
  const bool stand = v.behaviour == BehaviourKind::kStand;
  const char* parts[] = {"task=",   behaviour::BalanceTaskName(v.task), " balance=", v.balance_enabled ? "on" : "off",
                         " fcomp=", v.force_compensation ? "on" : "off", " gravity=", g,
                         stand ? "" : " behaviour=", stand ? "" : BehaviourKindName(v.behaviour),
                         walking ? " walk=" : "", w, v.recovery ? " recovery=on" : ""};
  std::size_t len = 0;
  bool fits = true;
  for (const char* part : parts) {
    for (const char* c = part; *c != '\0'; ++c) {
      if (len + 1 < n) {
        out[len++] = *c;
      } else {
        fits = false;
      }
    }
  }
  out[len] = '\0';
  return fits;
}

Status MakeControllerConfig(const ControllerVariant& variant, ControllerConfig* config) {
  ControllerConfig c;
  const Status s = MakeDefaultControllerConfig(variant.task, &c);
  if (s != Status::kOk) return s;
  c.balance_enabled = variant.balance_enabled;
  c.force_compensation = c.offset_com_target = variant.force_compensation;
  if (variant.gravity_mps2 > 0.0) c.estimator.gravity_mps2 = c.fall.gravity_mps2 = variant.gravity_mps2;
  c.behaviour = variant.behaviour;
  if (variant.behaviour == BehaviourKind::kManipulate) {
    // The IK's CoM target leans into the CoM offset (the ID's CoM target is the IK's CoM, Eq. 4.4),
    // so the ID-level offset is off; the external-force term F_err stays the controller's.
    c.manipulation.lean_into_com_offset = variant.force_compensation;
    c.offset_com_target = false;
  }
  if (variant.walk_speed_mps >= 0.0) {
    c.behaviour = BehaviourKind::kWalk;
    walking::ApplyWalkingIdWeights(&c.id);          // the walking tuning (walking_config.h)
    c.joint.alpha = walking::kWalkingVelocityAlpha;  // Eq. 4.1 alpha for walking
    // The planner as the slower task: requested in the tick, solved after it (RunPlannerWork).
    c.walking.handoff.synchronous = false;
    c.walk_command = walking::MotionCommand{};
    c.walk_command.kind = walking::MotionKind::kWalkVelocity;
    c.walk_command.velocity.vx_mps = variant.walk_speed_mps;
  }
  if (variant.recovery) ApplyRecoveryConfig(&c);
  *config = c;
  return Status::kOk;
}

}  // namespace fw::controller
