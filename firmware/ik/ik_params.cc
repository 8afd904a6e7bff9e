// ik_params.cc: default parameters of the QP inverse kinematics from the generated robot model,
// and their validation.
#include "firmware/ik/ik_params.h"

#include <cmath>

namespace fw::ik {
namespace {

using Model = RobotModel;

bool FinitePositive(double x) { return std::isfinite(x) && x > 0.0; }
bool FiniteNonNegative(double x) { return std::isfinite(x) && x >= 0.0; }
bool FrameValid(int f) { return f >= 0 && f < Model::kNumFrames; }

}  // namespace

Status MakeDefaultIkParams(IkParams* params, double joint_limit_margin_rad, double max_joint_speed_radps,
                           double collision_margin_m) {
  if (!FiniteNonNegative(joint_limit_margin_rad) || !FinitePositive(max_joint_speed_radps) ||
      !FiniteNonNegative(collision_margin_m)) {
    return Status::kInvalidInput;
  }
  IkParams p;
  p.sole_frames = {model::FindFrame<Model>("l_sole"), model::FindFrame<Model>("r_sole")};
  p.hand_frames = {model::FindFrame<Model>("l_palm"), model::FindFrame<Model>("r_palm")};
  p.pelvis_frame = 0;
  p.torso_frame = model::FindFrame<Model>("utorso");
  for (int f : {p.sole_frames[0], p.sole_frames[1], p.hand_frames[0], p.hand_frames[1]}) {
    if (f < 0) return Status::kNotFound;
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const model::JointInfo& info = Model::kJoints[static_cast<std::size_t>(j)];
    double lo = info.lower, hi = info.upper;
    if (std::isfinite(lo) && std::isfinite(hi)) {
      const double m = std::fmin(joint_limit_margin_rad, 0.25 * (hi - lo));
      lo += m;
      hi -= m;
    }
    p.q_min_rad[j] = lo;
    p.q_max_rad[j] = hi;
    p.qd_max_radps[j] = std::fmin(info.velocity_limit, max_joint_speed_radps);
  }
  const Status s = MakeDefaultCapsulePairs(collision_margin_m, &p.collision_pairs);
  if (!Ok(s)) return s;
  *params = p;
  return Status::kOk;
}

Status ValidateIkParams(const IkParams& p) {
  const IkWeights& w = p.weights;
  const double ws[] = {w.joint, w.com, w.torso, w.pelvis, w.foot, w.velocity_change, w.hand_linear, w.hand_angular};
  for (double x : ws) {
    if (!FiniteNonNegative(x)) return Status::kInvalidInput;
  }
  if (!FinitePositive(w.floor)) return Status::kInvalidInput;
  const IkGains& g = p.gains;
  const double gs[] = {g.com_kp, g.torso_kp, g.pelvis_kp, g.foot_kp, g.joint_kp, g.hand_kp_linear, g.hand_kp_angular,
                       g.hand_max_speed_mps, g.hand_max_angular_speed_radps};
  for (double x : gs) {
    if (!FiniteNonNegative(x)) return Status::kInvalidInput;
  }
  if (!FinitePositive(p.dt_s) || !FinitePositive(p.max_recovery_speed_mps) || !FinitePositive(p.collision_gain_per_s) ||
      !FiniteNonNegative(p.collision_influence_m) || !(p.anchor_alpha >= 0.0 && p.anchor_alpha <= 1.0) ||
      p.max_qp_iterations < 1) {
    return Status::kInvalidInput;
  }
  for (int f : {p.sole_frames[0], p.sole_frames[1], p.hand_frames[0], p.hand_frames[1], p.pelvis_frame}) {
    if (!FrameValid(f)) return Status::kInvalidInput;
  }
  if (p.torso_frame < -1 || p.torso_frame >= Model::kNumFrames) return Status::kInvalidInput;
  for (int j = 0; j < kNumJoints; ++j) {
    // Continuous joints may have infinite limits; NaN or crossed limits are errors.
    if (std::isnan(p.q_min_rad[j]) || std::isnan(p.q_max_rad[j]) || !(p.q_min_rad[j] < p.q_max_rad[j]) ||
        !FinitePositive(p.qd_max_radps[j])) {
      return Status::kInvalidInput;
    }
  }
  for (const CapsulePair& c : p.collision_pairs) {
    if (c.capsule_a < 0 || c.capsule_a >= kNumCapsules || c.capsule_b < 0 || c.capsule_b >= kNumCapsules ||
        !FiniteNonNegative(c.margin_m)) {
      return Status::kInvalidInput;
    }
    if (Model::kCapsules[static_cast<std::size_t>(c.capsule_a)].body ==
        Model::kCapsules[static_cast<std::size_t>(c.capsule_b)].body) {
      return Status::kInvalidInput;
    }
  }
  if (!p.com_limit_lower_m.allFinite() || !p.com_limit_upper_m.allFinite() ||
      !(p.com_limit_lower_m.array() < p.com_limit_upper_m.array()).all()) {
    return Status::kInvalidInput;
  }
  for (const CartesianLimit& l : p.cartesian_limits) {
    if (!FrameValid(l.frame)) return Status::kInvalidInput;
    for (int k = 0; k < 3; ++k) {
      if (std::isnan(l.lower_m[k]) || std::isnan(l.upper_m[k]) || l.lower_m[k] == kInfinity ||
          l.upper_m[k] == -kInfinity || !(l.lower_m[k] <= l.upper_m[k])) {
        return Status::kInvalidInput;
      }
    }
  }
  return Status::kOk;
}

}  // namespace fw::ik
