// footstep_generator.cc: velocity command -> footsteps (see the header).
#include "firmware/walking/footstep_generator.h"

#include <cmath>

namespace fw::walking {

FootPose AdvanceFrame(const FootPose& c, const VelocityCommand& v) {
  const double t = v.step_time_s;
  FootPose n = c;
  const double dyaw = v.wz_radps * t;
  n.pos_m.head<2>() += Rot2(c.yaw_rad + 0.5 * dyaw) * Vec2(v.vx_mps * t, v.vy_mps * t);
  n.yaw_rad = WrapAngle(c.yaw_rad + dyaw);
  return n;
}

FootSide PreferredFirstSwing(const VelocityCommand& v) {
  if (v.vy_mps != 0.0) return v.vy_mps > 0.0 ? FootSide::kLeft : FootSide::kRight;
  if (v.wz_radps != 0.0) return v.wz_radps > 0.0 ? FootSide::kLeft : FootSide::kRight;
  return FootSide::kLeft;
}

Status GenerateFootsteps(const GeneratorInput& in, const WalkLimits& limits, GeneratorOutput* out,
                         CommandCheck* check) {
  out->steps.Clear();
  out->closes = false;
  out->distance_m = 0.0;
  *check = CommandCheck{};
  const VelocityCommand& v = in.velocity;
  if (!Ok(ValidateWalkLimits(limits)) || !Finite(in.left) || !Finite(in.right) || !std::isfinite(v.vx_mps) ||
      !std::isfinite(v.vy_mps) || !std::isfinite(v.wz_radps) || !(v.step_time_s > 0.0) ||
      !std::isfinite(v.step_time_s) || !(in.width_m > 0.0) || !std::isfinite(in.width_m) || in.count < 1 ||
      in.count > static_cast<int>(kMaxCommandFootsteps) || std::isnan(in.remaining_distance_m) ||
      (in.first_swing != FootSide::kLeft && in.first_swing != FootSide::kRight)) {
    check->status = Status::kInvalidInput;
    return Status::kInvalidInput;
  }
  FootPose feet[2] = {in.left, in.right};
  const FootSide stance_side = OtherSide(in.first_swing);
  const FootPose& stance = feet[SideIndex(stance_side)];
  FootPose centre = Compose(stance, FootPose{Vec3(0.0, -LateralSign(stance_side) * 0.5 * in.width_m, 0.0), 0.0});
  const double step_distance = std::hypot(v.vx_mps, v.vy_mps) * v.step_time_s;
  double remaining = in.remaining_distance_m;
  FootSide side = in.first_swing;
  // A distance limit already used up: the first step closes.
  bool closing = in.remaining_distance_m >= 0.0 && in.remaining_distance_m <= 0.0;
  for (int k = 0; k < in.count; ++k) {
    const bool last = k == in.count - 1;
    out->step_distance_m[static_cast<std::size_t>(k)] = 0.0;
    closing = closing || (last && in.close_after);
    if (!closing) {
      VelocityCommand vk = v;
      if (remaining >= 0.0 && step_distance > remaining) {
        // Shorten this step to the remaining distance; the next one closes.
        const double f = step_distance > 0.0 ? remaining / step_distance : 0.0;
        vk.vx_mps *= f;
        vk.vy_mps *= f;
        vk.wz_radps *= f;
        closing = true;
      }
      centre = AdvanceFrame(centre, vk);
      const double d = std::hypot(vk.vx_mps, vk.vy_mps) * vk.step_time_s;
      out->distance_m += d;
      out->step_distance_m[static_cast<std::size_t>(k)] = d;
      if (remaining >= 0.0) remaining = std::fmax(0.0, remaining - d);
      if (remaining == 0.0 && in.remaining_distance_m >= 0.0) closing = true;
    } else {
      out->closes = true;  // this step is the closing one
    }
    FootstepTarget s;
    s.side = side;
    s.duration_s = v.step_time_s;
    // The foot on the side of the lateral motion (turn) leads by half a step of it, the other
    // trails by as much: the trailing foot returns to the nominal width (parallel to the lead),
    // the leading one opens by a full stride. A closing step has neither.
    double lateral = 0.0, yaw = 0.0;
    if (!out->closes) {
      const double t = v.step_time_s;
      lateral = (LateralSign(side) * v.vy_mps > 0.0 ? 0.5 : -0.5) * v.vy_mps * t;
      yaw = (LateralSign(side) * v.wz_radps > 0.0 ? 0.5 : -0.5) * v.wz_radps * t;
    }
    const FootPose wanted =
        Compose(centre, FootPose{Vec3(0.0, LateralSign(side) * 0.5 * in.width_m + lateral, 0.0), yaw});
    s.pose = SaturateStep(feet[SideIndex(OtherSide(side))], side, wanted, limits, check);
    feet[SideIndex(side)] = s.pose;
    IgnoreStatus(out->steps.PushBack(s), "in.count <= kMaxCommandFootsteps, checked above");
    if (out->closes) break;
    side = OtherSide(side);
  }
  check->status = Status::kOk;
  return Status::kOk;
}

}  // namespace fw::walking
