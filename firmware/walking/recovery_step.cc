// recovery_step.cc: the recovery-step trigger and footsteps (see the header).
#include "firmware/walking/recovery_step.h"

#include <cmath>

namespace fw::walking {
namespace {

bool FiniteRect(const SoleRectangle& r) {
  return std::isfinite(r.x_min_m) && std::isfinite(r.x_max_m) && std::isfinite(r.y_min_m) && std::isfinite(r.y_max_m) &&
         r.x_min_m < r.x_max_m && r.y_min_m < r.y_max_m;
}

bool FiniteInput(const RecoveryInput& in) {
  bool ok = in.com_m.allFinite() && in.com_vel_mps.allFinite() && std::isfinite(in.gravity_mps2) &&
            in.gravity_mps2 > 0.0 && std::isfinite(in.stance_width_m) && in.stance_width_m >= 0.0;
  for (std::size_t k = 0; k < 2; ++k) ok = ok && Finite(in.feet[k]) && FiniteRect(in.soles[k]);
  return ok;
}

// The support frame: the soles' midpoint and their mean heading.
FootPose SupportFrame(const RecoveryInput& in) {
  const double yaw = WrapAngle(in.feet[1].yaw_rad + 0.5 * WrapAngle(in.feet[0].yaw_rad - in.feet[1].yaw_rad));
  return FootPose{0.5 * (in.feet[0].pos_m + in.feet[1].pos_m), yaw};
}

// sqrt(g / z), z the CoM height above the mean sole height; 0 when the CoM is not above them.
double Omega(const RecoveryInput& in) {
  const double z = in.com_m.z() - 0.5 * (in.feet[0].pos_m.z() + in.feet[1].pos_m.z());
  return z > 0.1 ? std::sqrt(in.gravity_mps2 / z) : 0.0;
}

}  // namespace

Status ValidateRecoveryConfig(const RecoveryConfig& c) {
  const double v[] = {c.trigger_excursion_m, c.lateral_trigger_excursion_m, c.step_time_s, c.predict_s, c.reach_tolerance_m, c.arm_delay_s, c.confirm_s};
  for (double x : v) {
    if (!std::isfinite(x)) return Status::kInvalidInput;
  }
  if (c.step_time_s < 0.5 || c.predict_s < 0.0 || c.reach_tolerance_m <= 0.0 || c.arm_delay_s < 0.0 || c.confirm_s < 0.0 ||
      c.max_steps < 2 || c.max_steps > kMaxRecoverySteps || std::fabs(c.trigger_excursion_m) > 0.5 ||
      std::fabs(c.lateral_trigger_excursion_m) > 0.5) {
    return Status::kInvalidInput;
  }
  return Status::kOk;
}

Status EvaluateRecoveryTrigger(const RecoveryConfig& c, const RecoveryInput& in, RecoveryTriggerOutput* out) {
  *out = RecoveryTriggerOutput{};
  if (!FiniteInput(in) || !Ok(ValidateRecoveryConfig(c))) return Status::kInvalidInput;
  const double omega = Omega(in);
  if (!(omega > 0.0)) return Status::kInvalidInput;
  const FootPose frame = SupportFrame(in);
  const Vec2 xi = in.com_m.head<2>() + in.com_vel_mps.head<2>() / omega;
  // Bounding box of both soles' rectangles in the support frame.
  double x_lo = 1e9, x_hi = -1e9, y_lo = 1e9, y_hi = -1e9;
  for (std::size_t k = 0; k < 2; ++k) {
    const SoleRectangle& r = in.soles[k];
    const double xs[2] = {r.x_min_m, r.x_max_m}, ys[2] = {r.y_min_m, r.y_max_m};
    for (double x : xs) {
      for (double y : ys) {
        const Vec2 world = in.feet[k].pos_m.head<2>() + Rot2(in.feet[k].yaw_rad) * Vec2(x, y);
        const Vec2 local = Rot2(frame.yaw_rad).transpose() * (world - frame.pos_m.head<2>());
        x_lo = std::fmin(x_lo, local.x());
        x_hi = std::fmax(x_hi, local.x());
        y_lo = std::fmin(y_lo, local.y());
        y_hi = std::fmax(y_hi, local.y());
      }
    }
  }
  const Vec2 d = xi - frame.pos_m.head<2>();
  const Vec2 local = Rot2(frame.yaw_rad).transpose() * d;
  out->excursion_x_m = std::fmax(local.x() - x_hi, x_lo - local.x());
  out->excursion_y_m = std::fmax(local.y() - y_hi, y_lo - local.y());
  out->excursion_m = std::fmax(out->excursion_x_m, out->excursion_y_m);
  out->capture_xy_m = xi;
  out->direction = d.norm() > 1e-9 ? Vec2(d / d.norm()) : Vec2::Zero();
  out->omega_radps = omega;
  out->fire = out->excursion_x_m > c.trigger_excursion_m || out->excursion_y_m > c.lateral_trigger_excursion_m;
  return Status::kOk;
}

Status PlanRecoverySteps(const RecoveryConfig& c, const RecoveryInput& in, const WalkLimits& limits,
                         FootstepList* steps) {
  steps->Clear();
  if (!Ok(ValidateRecoveryConfig(c)) || !FiniteInput(in) || !Ok(ValidateWalkLimits(limits))) {
    return Status::kInvalidInput;
  }
  const double omega = Omega(in);
  if (!(omega > 0.0)) return Status::kInvalidInput;
  const FootPose frame = SupportFrame(in);
  const Vec2 centre = frame.pos_m.head<2>();
  const Vec2 xi0 = in.com_m.head<2>() + in.com_vel_mps.head<2>() / omega;
  // LIPM divergence of xi with the CoP held at the support centre until the first touchdown.
  const Vec2 xi = centre + std::exp(omega * c.predict_s) * (xi0 - centre);
  const Vec2 lateral = Rot2(frame.yaw_rad) * Vec2(0.0, 1.0);
  const FootSide first = lateral.dot(xi - centre) >= 0.0 ? FootSide::kLeft : FootSide::kRight;
  const double width =
      in.stance_width_m > 0.0 ? in.stance_width_m : std::fabs(lateral.dot((in.feet[0].pos_m - in.feet[1].pos_m).head<2>()));
  std::array<FootPose, 2> goal{};
  for (std::size_t k = 0; k < 2; ++k) {
    const double sign = k == 0 ? 1.0 : -1.0;
    goal[k].pos_m.head<2>() = xi + sign * 0.5 * width * lateral;
    goal[k].pos_m.z() = in.feet[k].pos_m.z();
    goal[k].yaw_rad = frame.yaw_rad;
  }
  std::array<FootPose, 2> feet = in.feet;
  FootSide side = first;
  for (int k = 0; k < c.max_steps; ++k) {
    const std::size_t i = static_cast<std::size_t>(SideIndex(side));
    CommandCheck check;
    FootstepTarget t;
    t.side = side;
    t.duration_s = c.step_time_s;
    t.pose = SaturateStep(feet[static_cast<std::size_t>(SideIndex(OtherSide(side)))], side, goal[i], limits, &check);
    const Status s = steps->PushBack(t);
    if (!Ok(s)) return s;
    feet[i] = t.pose;
    const bool reached = (feet[0].pos_m - goal[0].pos_m).head<2>().norm() <= c.reach_tolerance_m &&
                         (feet[1].pos_m - goal[1].pos_m).head<2>().norm() <= c.reach_tolerance_m;
    if (k >= 1 && reached) break;
    side = OtherSide(side);
  }
  return Status::kOk;
}

}  // namespace fw::walking
