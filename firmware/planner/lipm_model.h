// lipm_model.h: the constant-height Linear Inverted Pendulum (LIPM) in x and y, Euler-discretised.
#pragma once

#include "firmware/core/types.h"
#include "firmware/robot/robot_constants.h"

namespace fw::planner {

// State X = (x, y, xd, yd): horizontal CoM position [m] and velocity [m/s], world frame.
// Control u = (px, py): CoP [m, world]. xdd = w^2 (x - px), ydd = w^2 (y - py), w^2 = g / z0.
// Discrete: X' = A X + B u with explicit Euler at dt (the LIPM variant of the Ch. 2 planner).
struct LipmModel {
  static constexpr int kNx = 4;
  static constexpr int kNu = 2;
  static constexpr bool kLinear = true;
  using State = Vec<kNx>;
  using Control = Vec<kNu>;
  using StateMat = Mat<kNx, kNx>;
  using InputMat = Mat<kNx, kNu>;
  using ControlMat = Mat<kNu, kNu>;
  using GainMat = Mat<kNu, kNx>;

  double com_height_m = robot::kNominalComHeight_m;
  double gravity_mps2 = robot::kGravity_mps2;
  double dt_s = 0.01;

  double OmegaSquared() const { return gravity_mps2 / com_height_m; }
  State Step(const State& x, const Control& u) const;
  void Linearize(const State& x, const Control& u, StateMat& fx, InputMat& fu) const;
  // Linear model: all second-order terms vanish (outputs set to zero).
  void ContractSecondOrder(const State& x, const Control& u, const State& lambda, StateMat& hxx,
                           GainMat& hux, ControlMat& huu) const;
  bool StateAdmissible(const State& x) const { return x.allFinite(); }
  // CoM at rest above the reference CoP; the height argument is ignored (constant height).
  void Desired(const Vec2& cop_xy_m, double com_z_m, State& x_des, Control& u_des) const;
  // The horizontal entries of thesis Eq. 2.5: Q = diag(1e-4, 1e-4, 1e-2, 1e-2), R = I.
  static StateMat DefaultQ();
  static ControlMat DefaultR();
};

}  // namespace fw::planner
