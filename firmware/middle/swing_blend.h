// swing_blend.h: swing-foot target acceleration that blends in the optimised foot placement
// (thesis Eq. 5.4).
#pragma once

#include "firmware/core/types.h"

namespace fw::middle {

// alpha of Eq. 5.4: (t - t_LO) / T_SS during the swing, 1 afterwards (0 before liftoff).
// Non-finite arguments or T_SS <= 0 give 1 (the full correction).
double SwingBlendAlpha(double t_s, double liftoff_s, double swing_duration_s);

struct SwingBlendInput {
  Vec3 x_des_m = Vec3::Zero();      // spline pose x_d* (position part) [m, world]
  Vec3 xd_des_mps = Vec3::Zero();   // spline velocity [m/s]
  Vec3 xdd_des_mps2 = Vec3::Zero(); // spline acceleration [m/s^2]
  Vec3 planned_m = Vec3::Zero();    // original footstep p* [m]
  Vec3 optimised_m = Vec3::Zero();  // foot placement p from the QP [m]
  Vec3 x_m = Vec3::Zero();          // measured swing-foot position [m]
  Vec3 xd_mps = Vec3::Zero();       // measured swing-foot velocity [m/s]
  double kp_per_s2 = 100.0;         // position gain [1/s^2]
  double kd_per_s = 20.0;           // velocity gain [1/s]
  double t_s = 0.0;
  double liftoff_s = 0.0;
  double swing_duration_s = 0.5;
};

// xdd* = Kp (x_d* + alpha (p - p*) - x) + Kd (xd_d* - xd) + xdd_d*   (Eq. 5.4) [m/s^2].
Vec3 SwingTargetAcceleration(const SwingBlendInput& in);

}  // namespace fw::middle
