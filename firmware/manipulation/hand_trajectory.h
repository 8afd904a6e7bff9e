// hand_trajectory.h: the interpolated desired hand motion of thesis 4.3.1: position by a quintic
// spline per world axis, orientation by slerp along a quintic time scaling, with nudging (a new or
// shifted target while a motion runs re-plans from the current sampled state: position, velocity
// and acceleration continuous; the slerp starts at the current orientation with the current
// angular rate along its new axis).
#pragma once

#include <array>

#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/core/quintic.h"

namespace fw::manipulation {

// A desired hand pose and its derivatives at one time (world axes).
struct HandSample {
  Vec3 pos_m = Vec3::Zero();
  Mat3 rot = Mat3::Identity();
  Vec3 vel_mps = Vec3::Zero();
  Vec3 angvel_radps = Vec3::Zero();
  Vec3 acc_mps2 = Vec3::Zero();
};

struct HandMotionLimits {
  double max_speed_mps = 0.25;          // peak Cartesian speed of a planned move
  double max_angular_speed_radps = 0.8;
  double min_duration_s = 0.5;
};

// Quintic peak speed over mean speed for a rest-to-rest move (15/8).
inline constexpr double kQuinticPeakFactor = 1.875;

class HandTrajectory {
 public:
  // Holds pose (p, R) from now on.
  void Hold(const Vec3& pos_m, const Mat3& rot);
  // Moves from the state sampled at t_s to (pos, rot), arriving at rest after duration_s; a
  // duration_s <= 0 picks the shortest duration within limits. kInvalidInput for non-finite input
  // or a non-rotation (the trajectory is unchanged).
  Status MoveTo(double t_s, const Vec3& pos_m, const Mat3& rot, double duration_s, const HandMotionLimits& limits);
  // Nudging: shifts the current goal by (dp, rotation vector dr, world axes) and re-plans from
  // the state at t_s with the shortest duration within limits.
  Status Nudge(double t_s, const Vec3& dp_m, const Vec3& drot_rad, const HandMotionLimits& limits);
  HandSample Sample(double t_s) const;
  bool Finished(double t_s) const { return t_s >= t0_s_ + duration_s_; }
  const Vec3& goal_pos() const { return goal_pos_; }
  const Mat3& goal_rot() const { return goal_rot_; }

 private:
  std::array<Quintic, 3> axis_{};
  Quintic blend_;               // slerp fraction s(t), 0 -> 1
  Quat q_start_ = Quat::Identity();
  Quat q_goal_ = Quat::Identity();
  Vec3 rot_axis_ = Vec3::UnitZ();  // world axis of the slerp rotation
  double rot_angle_ = 0.0;
  double t0_s_ = 0.0;
  double duration_s_ = 0.0;
  Vec3 goal_pos_ = Vec3::Zero();
  Mat3 goal_rot_ = Mat3::Identity();
};

}  // namespace fw::manipulation
