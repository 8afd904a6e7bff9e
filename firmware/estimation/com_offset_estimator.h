// com_offset_estimator.h: CoM offset / external force estimator on LIPM dynamics (thesis 3.7,
// Eq. 3.43-3.44, after [103]): explains the difference between the model CoM and the CoM the
// measured CoP implies as an offset x_err, or equivalently a horizontal force F_err at the CoM.
#pragma once

#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/estimation/steady_state_kalman.h"

namespace fw::estimation {

// Noise model of the offset filter (standard deviations). The kinematic CoM velocity carries the
// gyro bias times the CoM-to-foot lever arm (1e-3 rad/s * 1 m = 1 mm/s in the simulation), which
// the filter would integrate into a ramping offset; it is therefore weighted weakly (1 m/s) and
// the offset is found from the CoM position and the LIPM dynamics (statically: CoP - model CoM).
struct ComOffsetNoise {
  double com_walk_m_per_sqrt_s = 1e-3;        // true CoM position, unmodelled motion
  double com_vel_walk_mps_per_sqrt_s = 0.05;  // true CoM velocity (LIPM model error, pushes)
  double offset_walk_m_per_sqrt_s = 5e-3;     // the offset itself (sets how fast it adapts)
  double com_fk_m = 2e-3;                     // model CoM from kinematics
  double com_vel_fk_mps = 1.0;                // model CoM velocity: weak on purpose (see above)
};

// Per horizontal axis (x and y share one gain), state s = [c; cdot; e]:
//   c the true CoM, cdot its velocity, e = x_err = c - c_fk (Eq. 3.43), world axes;
//   process   c += cdot dt, cdot += w^2 (c - p_cop) dt, e += 0  (LIPM, w^2 = g / z),
//   measured  y = [c_fk; cdot_fk] = [c - e; cdot].
// F_err = m g / z * e (Eq. 3.44), z the height of the model CoM above the support; the
// whole-body controller uses h' = h - J_com^T F_err (Eq. 3.45).
class ComOffsetEstimator {
 public:
  static constexpr int kMaxRiccatiIterations = 64;
  static constexpr double kRiccatiTolerance = 1e-13;

  // Designs the steady-state gain for the LIPM height lipm_height_m (m) and tick dt_s.
  // kOk; kInvalidInput for non-positive or non-finite arguments; else the Riccati status.
  Status Design(const ComOffsetNoise& noise, double lipm_height_m, double gravity_mps2, double dt_s);
  bool designed() const { return designed_; }

  // Starts at c = c_fk, cdot = cdot_fk, e = 0 (x and y of the arguments).
  void Reset(const Vec2& com_fk_m, const Vec2& com_vel_fk_mps);
  // One tick: LIPM prediction with the measured CoP, then the update with the model CoM.
  void Step(const Vec2& cop_m, const Vec2& com_fk_m, const Vec2& com_vel_fk_mps, double dt_s);
  // Without a CoP (no contact): the offset is held, c follows the model CoM.
  void Hold(const Vec2& com_fk_m, const Vec2& com_vel_fk_mps);

  Vec2 offset_m() const { return Vec2(x_(2), y_(2)); }
  Vec2 com_m() const { return Vec2(x_(0), y_(0)); }
  Vec2 com_vel_mps() const { return Vec2(x_(1), y_(1)); }
  const SteadyStateKalman<3, 2>& filter() const { return kf_; }
  double omega2() const { return omega2_; }
  // The process matrix the gain was designed for (tests and oracles).
  static Mat3 Transition(double omega2, double dt_s);

 private:
  void StepAxis(Vec3* s, double cop, double c_fk, double cd_fk, double dt_s) const;

  SteadyStateKalman<3, 2> kf_;
  bool designed_ = false;
  double omega2_ = 0.0;
  Vec3 x_ = Vec3::Zero(), y_ = Vec3::Zero();
};

}  // namespace fw::estimation
