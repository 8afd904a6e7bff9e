// motion_command.cc: validation and saturation of motion commands (see the header).
#include "firmware/walking/motion_command.h"

#include <cmath>
#include <cstring>

namespace fw::walking {
namespace {

bool FinitePositive(double x) { return std::isfinite(x) && x > 0.0; }

// Clamps *x into [lo, hi]; true when it was outside.
bool Clamp(double* x, double lo, double hi) {
  if (*x < lo) {
    *x = lo;
    return true;
  }
  if (*x > hi) {
    *x = hi;
    return true;
  }
  return false;
}

void Flag(CommandCheck* check, bool clamped, SaturationFlag f) {
  if (!clamped) return;
  check->saturated |= f;
  ++check->saturated_values;
}

Status Reject(CommandCheck* check, CommandError e, int index) {
  check->status = Status::kInvalidInput;
  check->error = e;
  check->error_index = index;
  return Status::kInvalidInput;
}

}  // namespace

const char* MotionKindName(MotionKind kind) {
  switch (kind) {
    case MotionKind::kNone: return "none";
    case MotionKind::kStand: return "stand";
    case MotionKind::kWalkVelocity: return "walk_velocity";
    case MotionKind::kWalkFootsteps: return "walk_footsteps";
    case MotionKind::kStop: return "stop";
  }
  return "unknown";
}

const char* CommandErrorName(CommandError e) {
  switch (e) {
    case CommandError::kNone: return "none";
    case CommandError::kNonFinite: return "a value is not finite";
    case CommandError::kNegativeTime: return "a step time is negative";
    case CommandError::kEmptyList: return "the footstep list is empty";
    case CommandError::kSameSideTwice: return "the same foot steps twice in a row (sides must alternate)";
    case CommandError::kBadSide: return "a side is neither left nor right";
    case CommandError::kBadLimits: return "the walking limits are invalid";
  }
  return "unknown";
}

void FormatSaturation(std::uint32_t flags, char* buf, std::size_t size) {
  if (size == 0) return;
  buf[0] = '\0';
  static constexpr struct {
    std::uint32_t bit;
    const char* name;
  } kNames[] = {{kSatForwardSpeed, "forward_speed"}, {kSatLateralSpeed, "lateral_speed"}, {kSatTurnRate, "turn_rate"},
                {kSatStepTime, "step_time"},         {kSatStepForward, "step_reach"},      {kSatStepWidth, "step_width"},
                {kSatCollision, "foot_collision"},   {kSatStepHeight, "step_height"},      {kSatStepYaw, "step_yaw"}};
  std::size_t used = 0;
  for (const auto& n : kNames) {
    if ((flags & n.bit) == 0) continue;
    const std::size_t len = std::strlen(n.name) + (used > 0 ? 1 : 0);
    if (used + len + 1 > size) break;
    if (used > 0) buf[used++] = ',';
    std::memcpy(buf + used, n.name, std::strlen(n.name) + 1);
    used += std::strlen(n.name);
  }
  if (used == 0 && size >= 5) std::memcpy(buf, "none", 5);
}

Status ValidateWalkLimits(const WalkLimits& l) {
  const double positive[] = {l.max_forward_mps,    l.max_lateral_mps,    l.max_turn_radps,      l.min_step_time_s,
                             l.max_step_time_s,    l.max_step_forward_m, l.max_step_width_m,    l.sole_half_length_m,
                             l.sole_half_width_m};
  for (double x : positive) {
    if (!FinitePositive(x)) return Status::kInvalidInput;
  }
  const double non_negative[] = {l.max_backward_mps, l.max_step_backward_m, l.max_step_up_m, l.max_step_down_m,
                                 l.max_yaw_outward_rad, l.max_yaw_inward_rad, l.collision_margin_m};
  for (double x : non_negative) {
    if (!std::isfinite(x) || x < 0.0) return Status::kInvalidInput;
  }
  if (!(l.min_step_time_s < l.max_step_time_s)) return Status::kInvalidInput;
  // The narrowest collision-free stance must fit under the widest step.
  const double yaw = l.max_yaw_outward_rad > l.max_yaw_inward_rad ? l.max_yaw_outward_rad : l.max_yaw_inward_rad;
  const double min_width = 2.0 * l.sole_half_width_m + l.collision_margin_m + l.sole_half_length_m * std::sin(yaw);
  if (!(min_width < l.max_step_width_m)) return Status::kInvalidInput;
  return Status::kOk;
}

double SaturateStepTime(double step_time_s, double default_step_time_s, const WalkLimits& limits, CommandCheck* check) {
  double t = step_time_s > 0.0 ? step_time_s : default_step_time_s;
  Flag(check, Clamp(&t, limits.min_step_time_s, limits.max_step_time_s), kSatStepTime);
  return t;
}

Status CheckVelocityCommand(const VelocityCommand& in, const WalkLimits& limits, double default_step_time_s,
                            VelocityCommand* out, CommandCheck* check) {
  *check = CommandCheck{};
  if (!Ok(ValidateWalkLimits(limits)) || !FinitePositive(default_step_time_s)) {
    return Reject(check, CommandError::kBadLimits, -1);
  }
  if (!std::isfinite(in.vx_mps) || !std::isfinite(in.vy_mps) || !std::isfinite(in.wz_radps) ||
      !std::isfinite(in.step_time_s)) {
    return Reject(check, CommandError::kNonFinite, -1);
  }
  if (in.step_time_s < 0.0) return Reject(check, CommandError::kNegativeTime, -1);
  VelocityCommand v = in;
  Flag(check, Clamp(&v.vx_mps, -limits.max_backward_mps, limits.max_forward_mps), kSatForwardSpeed);
  Flag(check, Clamp(&v.vy_mps, -limits.max_lateral_mps, limits.max_lateral_mps), kSatLateralSpeed);
  Flag(check, Clamp(&v.wz_radps, -limits.max_turn_radps, limits.max_turn_radps), kSatTurnRate);
  v.step_time_s = SaturateStepTime(in.step_time_s, default_step_time_s, limits, check);
  *out = v;
  check->status = Status::kOk;
  return Status::kOk;
}

FootPose SaturateStep(const FootPose& stance, FootSide swing, const FootPose& step, const WalkLimits& limits,
                      CommandCheck* check) {
  FootPose rel = Relative(stance, step);
  const double sign = LateralSign(swing);
  Flag(check, Clamp(&rel.pos_m.x(), -limits.max_step_backward_m, limits.max_step_forward_m), kSatStepForward);
  Flag(check, Clamp(&rel.pos_m.z(), -limits.max_step_down_m, limits.max_step_up_m), kSatStepHeight);
  // Yaw towards the swing side is outward.
  double yaw_out = sign * rel.yaw_rad;
  Flag(check, Clamp(&yaw_out, -limits.max_yaw_inward_rad, limits.max_yaw_outward_rad), kSatStepYaw);
  rel.yaw_rad = sign * yaw_out;
  // Lateral distance towards the swing side: at most the widest step, at least what keeps every
  // corner of the swing sole beyond the stance sole's edge plus the margin (y = const separates).
  double width = sign * rel.pos_m.y();
  const double reach = limits.sole_half_width_m * std::cos(rel.yaw_rad) +
                       limits.sole_half_length_m * std::fabs(std::sin(rel.yaw_rad));
  const double min_width = limits.sole_half_width_m + limits.collision_margin_m + reach;
  if (width < min_width) {
    width = min_width;
    Flag(check, true, kSatCollision);
  } else {
    Flag(check, Clamp(&width, min_width, limits.max_step_width_m), kSatStepWidth);
  }
  rel.pos_m.y() = sign * width;
  return Compose(stance, rel);
}

Status CheckFootstepList(const FootstepList& in, const FootPose& left, const FootPose& right, const WalkLimits& limits,
                         double default_step_time_s, FootstepList* out, CommandCheck* check) {
  *check = CommandCheck{};
  if (!Ok(ValidateWalkLimits(limits)) || !FinitePositive(default_step_time_s)) {
    return Reject(check, CommandError::kBadLimits, -1);
  }
  if (!Finite(left) || !Finite(right)) return Reject(check, CommandError::kNonFinite, -1);
  if (in.empty()) return Reject(check, CommandError::kEmptyList, -1);
  // Everything is checked before anything is saturated: a malformed list changes nothing.
  for (std::size_t i = 0; i < in.size(); ++i) {
    const FootstepTarget& f = in[i];
    const int index = static_cast<int>(i);
    if (f.side != FootSide::kLeft && f.side != FootSide::kRight) return Reject(check, CommandError::kBadSide, index);
    if (!Finite(f.pose) || !std::isfinite(f.duration_s)) return Reject(check, CommandError::kNonFinite, index);
    if (f.duration_s < 0.0) return Reject(check, CommandError::kNegativeTime, index);
    if (i > 0 && f.side == in[i - 1].side) return Reject(check, CommandError::kSameSideTwice, index);
  }
  out->Clear();
  FootPose feet[2] = {left, right};
  for (const FootstepTarget& f : in) {
    FootstepTarget s = f;
    const FootPose& stance = feet[SideIndex(OtherSide(f.side))];
    s.pose = SaturateStep(stance, f.side, f.pose, limits, check);
    s.duration_s = SaturateStepTime(f.duration_s, default_step_time_s, limits, check);
    feet[SideIndex(f.side)] = s.pose;
    IgnoreStatus(out->PushBack(s), "the same capacity as the list it is copied from");
  }
  check->status = Status::kOk;
  return Status::kOk;
}

}  // namespace fw::walking
