// fall_prevention.h: fall detection of thesis 4.3.4 with the corrected capture point (CCP):
// the LIPM capture point x + xdot / omega (omega = sqrt(g / z)) plus the estimated CoM offset of
// thesis 3.7 (Eq. 3.43: the net effect of an external force and the CoM modelling error), checked
// every tick against the convex hull of the supporting foot corners.
//
//   static fw::safety::FallPrevention fp;   fp.Configure(config);
//   every tick: fp.Check(input, &check);      // check.triggered latches
//   operator reset: fp.Reset();
//
// A near fall is a CCP closer than margin_m to the hull's edge, or outside it, for confirm_ticks
// ticks in a row; it latches `triggered` until Reset (the behaviour then stops its trajectories,
// holds its posture and refuses motion commands). No support points (no foot in contact) counts
// as outside. Non-finite input returns kInvalidInput and changes nothing.
#pragma once

#include <array>

#include "firmware/robot/robot_constants.h"
#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/safety/support_hull.h"

namespace fw::safety {

struct FallPreventionConfig {
  // Trigger distance to the support edge, m: inside the hull but closer than this is a near fall.
  // Chosen in the ODE simulation (a 150 N backward pull on the right hand during a reach to
  // 1.5 m): at 2 cm the freeze came too late (the CoM offset estimate lags a sudden force, so
  // the CCP trails the real danger) and the robot fell; 4, 5 and 6 cm all saved it.
  double margin_m = 0.05;
  // Consecutive near-fall ticks before the latch (rejects single-tick estimate noise).
  int confirm_ticks = 3;
  double gravity_mps2 = robot::kGravity_mps2;
  // LIPM height floor, m (omega = sqrt(g / max(z, min_lipm_height_m))).
  double min_lipm_height_m = 0.2;
};

// kOk when the margin is finite (it may be negative: trigger only beyond the edge), confirm_ticks
// >= 1, gravity and the height floor finite and positive; kInvalidInput otherwise.
Status ValidateFallPreventionConfig(const FallPreventionConfig& config);

struct FallInput {
  double t_s = 0.0;
  Vec3 com_m = Vec3::Zero();          // model CoM, world, m
  Vec3 com_vel_mps = Vec3::Zero();    // its velocity, world, m/s
  Vec2 com_offset_m = Vec2::Zero();   // x_err of Eq. 3.43 (0 when the estimator has none yet)
  double lipm_height_m = 0.0;         // CoM height above the support, m
  std::array<Vec2, kMaxSupportPoints> support_points{};  // corners of the feet in contact, world xy
  int num_support_points = 0;
};

struct FallCheck {
  Status status = Status::kNotReady;
  Vec2 capture_point_m = Vec2::Zero();            // x + xdot / omega
  Vec2 corrected_capture_point_m = Vec2::Zero();  // plus the CoM offset
  double omega_per_s = 0.0;
  double ccp_distance_m = 0.0;   // signed distance of the CCP to the support hull (> 0 inside)
  bool near_fall = false;        // this tick
  bool triggered = false;        // latched
  double trigger_t_s = -1.0;     // time it latched, -1 if not
  SupportHull hull;
};

class FallPrevention {
 public:
  // kOk or kInvalidInput (unconfigured afterwards); Reset follows.
  Status Configure(const FallPreventionConfig& config);
  // Clears the latch and the confirmation count (the operator's manual recovery).
  void Reset();
  // One tick. kOk; kNotReady (unconfigured); kInvalidInput (non-finite input, a bad point count:
  // nothing changes, out->triggered reports the latch).
  Status Check(const FallInput& in, FallCheck* out);

  bool triggered() const { return triggered_; }
  double trigger_t_s() const { return trigger_t_s_; }
  const FallCheck& last() const { return last_; }

 private:
  FallPreventionConfig config_;
  bool configured_ = false;
  bool triggered_ = false;
  double trigger_t_s_ = -1.0;
  int near_run_ = 0;
  FallCheck last_;
};

}  // namespace fw::safety
