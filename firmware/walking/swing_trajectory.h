// swing_trajectory.h: the swing foot's desired motion from the liftoff pose to the touchdown pose
// (thesis 4.1.2, 4.2: quintic splines; 4.1.1 heel strike: a desired touchdown pitch), as the
// x_d*, xd_d*, xdd_d* of Eq. 3.19 for the ID QP's swing foot term.
//
// Height: two quintic segments through an apex at clearance_m above the higher of the two soles,
// reached at apex_fraction of the swing with zero vertical velocity and a shared downward
// acceleration (continuous to the second derivative). The touchdown ends at touchdown_velocity
// (<= 0, m/s) so the foot arrives moving down. Horizontal position and orientation move on a
// rest-to-rest quintic over [xy_start_fraction, xy_end_fraction] of the swing, so the foot rises
// before it travels and comes down vertically at the end. Orientation: R(s) = R0 Exp(s phi),
// phi = Log(R0' R1), s the quintic fraction (a slerp with a quintic time law).
#pragma once

#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/core/quintic.h"
#include "firmware/wbc/id_targets.h"

namespace fw::walking {

struct SwingShape {
  double clearance_m = 0.06;          // apex above the higher sole
  double apex_fraction = 0.5;         // of the swing time
  double xy_start_fraction = 0.0;     // horizontal motion starts (fraction of the swing)
  double xy_end_fraction = 0.9;       // ... and ends
  double touchdown_velocity_mps = 0.0;  // vertical velocity at touchdown (<= 0)
};

// kOk when fractions lie in [0, 1] with start < end, 0 < apex < 1, clearance >= 0,
// touchdown velocity <= 0, all finite.
Status ValidateSwingShape(const SwingShape& shape);

class SwingTrajectory {
 public:
  // Plans the swing from (p0, r0) at t0_s to (p1, r1) at t0_s + duration_s (world, m; rotations
  // are the sole axes in the world). kOk; kInvalidInput (non-finite pose, duration <= 0, bad
  // shape), the trajectory unchanged.
  Status Plan(const Vec3& p0, const Mat3& r0, const Vec3& p1, const Mat3& r1, double t0_s, double duration_s,
              const SwingShape& shape);
  // Step timing (thesis 6.1.1): re-plans the rest of the swing at t_s from `from` (the sole's
  // commanded position, velocity and acceleration now) to land at p1 at end_s (absolute). Each
  // coordinate is a quintic from its state now (continuous to the acceleration): x, y and the
  // orientation fraction reach rest at max(xy_end_fraction of the new swing, t_s + xy_end_fraction
  // of the time left); before the apex (more than 10 ms ahead at the new timing) z rises to it and
  // comes down as in Plan, after it z comes down from where it is. The liftoff t0 and the end
  // orientation stay. kOk; kNotReady (not planned); kInvalidInput (non-finite input, t_s outside
  // [start, end) or end_s <= t_s + 1 ms), the trajectory unchanged.
  Status Replan(double t_s, const wbc::FrameTarget& from, const Vec3& p1, double end_s, const SwingShape& shape);
  // Desired sole motion at t_s (clamped to the swing, and after a Replan to [its t_s, end]);
  // kNotReady before the first Plan.
  Status Sample(double t_s, wbc::FrameTarget* out) const;

  bool planned() const { return planned_; }
  double start_s() const { return t0_s_; }
  double end_s() const { return t0_s_ + duration_s_; }
  const Vec3& start_pos() const { return p0_; }
  const Vec3& end_pos() const { return p1_; }
  const Mat3& end_rot() const { return r1_; }
  double apex_z_m() const { return apex_z_; }
  bool replanned() const { return replanned_; }

 private:
  bool planned_ = false;
  double t0_s_ = 0.0, duration_s_ = 0.0;
  double t_xy0_ = 0.0, t_xy1_ = 0.0, t_apex_ = 0.0;
  Vec3 p0_ = Vec3::Zero(), p1_ = Vec3::Zero();
  Mat3 r0_ = Mat3::Identity(), r1_ = Mat3::Identity();
  Vec3 phi_ = Vec3::Zero();   // rotation vector of R0' R1 (R0 axes)
  double apex_z_ = 0.0;
  Quintic up_, down_, blend_;  // z up to the apex, z down from it, the 0..1 xy/rotation fraction
  double t_up0_ = 0.0;         // start of up_ (swing time; > 0 after a Replan before the apex)
  // After a Replan (replanned_): x and y on their own quintics and the rotation fraction on
  // blend_, all from t_re_ (swing time).
  bool replanned_ = false;
  double t_re_ = 0.0;
  Quintic x_, y_;
};

}  // namespace fw::walking
