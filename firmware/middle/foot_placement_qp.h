// foot_placement_qp.h: the receding-horizon foot placement QP of thesis 5.2.1 (Eq. 5.1-5.3).
#pragma once

#include "firmware/robot/robot_constants.h"
#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/middle/stepping_region.h"
#include "firmware/middle/value_samples.h"
#include "firmware/qp/qp_problem.h"
#include "firmware/qp/qp_result.h"
#include "firmware/qp/qp_solver.h"

namespace fw::middle {

struct FootPlacementInput {
  Vec4 com = Vec4::Zero();               // estimated CoM (x, y, xd, yd) now [m, m/s], world
  Vec2 stance_xy_m = Vec2::Zero();       // stance foot = CoP for the rest of the swing (point foot)
  double stance_yaw_rad = 0.0;
  planner::FootSide stance_side = planner::FootSide::kLeft;
  double time_to_touchdown_s = 0.0;      // t_TD: remaining swing time [s] (fixed timing, >= 0)
  double double_support_s = 0.0;         // T_DS, zero CoM acceleration during it (5.2.1)
  Vec2 planned_xy_m = Vec2::Zero();      // p*: the footstep planner's foothold [m]
  double placement_weight = 1.0;         // w of Eq. 5.3 [1/m^2 cost units]
  double omega_radps = robot::kNominalOmega_radps;  // sqrt(g / z), z = 0.88 m (thesis 5.2.2)
  SteppingRegion region{};
  const ValueSamples* samples = nullptr;  // X*_t, V_t at T_i after the next liftoff
};

struct FootPlacementOutput {
  Vec2 foot_xy_m = Vec2::Zero();   // optimised foothold p [m, world]
  Vec2 offset_stance_m = Vec2::Zero();  // p in the stance frame relative to the stance foot
  double cost = 0.0;               // Eq. 5.3 at p
  Vec4 com_touchdown = Vec4::Zero();  // X_TD predicted by Eq. 5.1
  Vec4 com_liftoff = Vec4::Zero();    // X_LO = X_TD + [xd_TD T_DS, yd_TD T_DS, 0, 0]
  int qp_iterations = 0;
  bool on_region_boundary = false;  // some bound of the stepping region is active
};

// Solves min_p sum_i (X_i - X*_i)' V_i (X_i - X*_i) + w |p - p*|^2 over the box region
// (Eq. 5.3), X_i = A(T_i) X_LO + B(T_i) p (Eq. 5.2). The unknown is the offset q in the stance
// frame (p = stance + R(yaw) q), so the region is two pairs of simple bounds: a 2-variable QP
// for fw::qp::Solver. Also evaluates the cost of a fixed foothold (step timing uses both).
// Statuses: kOk; kInvalidInput (non-finite input, no samples, t_TD < 0, w < 0, omega <= 0,
// empty region); the QP's statuses. Safe output on failure: p* projected into the region.
class FootPlacementQp {
 public:
  Status Solve(const FootPlacementInput& in, FootPlacementOutput& out);
  // Cost of Eq. 5.3 for the given foothold p (no optimisation); kInvalidInput as above.
  Status Evaluate(const FootPlacementInput& in, const Vec2& foot_xy_m, FootPlacementOutput& out);

 private:
  Status Build(const FootPlacementInput& in, FootPlacementOutput& out);
  double CostAt(const FootPlacementInput& in, const Vec2& q) const;

  qp::Problem<2, 0, 0> problem_;
  qp::Solver<2, 0, 0> solver_;
  qp::Result<2, 0, 0> result_;
  // Residual model of each sample: X_i - X*_i = r0_i + M_i q.
  std::array<Vec4, kNumValueSamples> r0_{};
  std::array<Mat<4, 2>, kNumValueSamples> m_{};
  Mat2 rot_ = Mat2::Identity();
};

bool FootPlacementInputValid(const FootPlacementInput& in);

}  // namespace fw::middle
