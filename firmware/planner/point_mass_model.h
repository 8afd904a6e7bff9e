// point_mass_model.h: the 3D point-mass CoM model of thesis Eq. 2.1, explicit-Euler discretised.
#pragma once

#include "firmware/core/types.h"
#include "firmware/robot/robot_constants.h"

namespace fw::planner {

// State X = (x, y, z, xd, yd, zd): CoM position [m] and velocity [m/s] in the world frame (z up).
// Control u = (px, py, Fz): commanded CoP [m, world] and vertical ground force [N].
// Continuous dynamics (Eq. 2.1): xdd = (x - px) Fz / (m z), ydd = (y - py) Fz / (m z),
// zdd = Fz / m - g. Discrete: X' = X + dt * Xdot(X, u) (explicit Euler, as the thesis
// discretises its LIPFM in Eq. 5.5), so the derivatives below are exact for the discrete map.
struct PointMassModel {
  static constexpr int kNx = 6;
  static constexpr int kNu = 3;
  static constexpr bool kLinear = false;
  using State = Vec<kNx>;
  using Control = Vec<kNu>;
  using StateMat = Mat<kNx, kNx>;
  using InputMat = Mat<kNx, kNu>;
  using ControlMat = Mat<kNu, kNu>;
  using GainMat = Mat<kNu, kNx>;

  double mass_kg = 180.0;     // Atlas-class total mass (thesis 5.2.2: 72 N s / 0.4 m/s = 180 kg)
  double gravity_mps2 = robot::kGravity_mps2;
  double dt_s = 0.01;         // knot spacing of the plan
  double min_height_m = 0.2;  // states below this height are rejected (1/z singularity)

  // One discrete step. Requires z > 0 (callers check StateAdmissible first).
  State Step(const State& x, const Control& u) const;
  // Jacobians of Step: fx = dX'/dX (6x6), fu = dX'/du (6x3).
  void Linearize(const State& x, const Control& u, StateMat& fx, InputMat& fu) const;
  // Second-order terms contracted with a costate lambda (6): hxx = sum_i lambda_i d2X'_i/dX2,
  // hux = sum_i lambda_i d2X'_i/du dX (3x6), huu = sum_i lambda_i d2X'_i/du2 (3x3).
  void ContractSecondOrder(const State& x, const Control& u, const State& lambda, StateMat& hxx,
                           GainMat& hux, ControlMat& huu) const;
  // Backward-pass products fx' V fx, fu' V fx and fu' V fu for Jacobians produced by
  // Linearize, using their block structure fx = [I dt*I; dt*C I], fu = [0; dt*D] (about a
  // quarter of the dense flops). V must be symmetric.
  void ValueProducts(const StateMat& fx, const InputMat& fu, const StateMat& v,
                     StateMat& fxt_v_fx, GainMat& fut_v_fx, ControlMat& fut_v_fu) const;
  // Full Hessians of component i of Step (i in 0..5), for tests and tools.
  void ComponentHessian(const State& x, const Control& u, int i, StateMat& hxx, GainMat& hux,
                        ControlMat& huu) const;
  // True when the state is finite and above min_height_m.
  bool StateAdmissible(const State& x) const;
  // Desired state and control for a reference CoP (world xy) and CoM height: the CoM at rest
  // above the CoP at height com_z_m, Fz* = m g (thesis 2.2, text after Eq. 2.4).
  void Desired(const Vec2& cop_xy_m, double com_z_m, State& x_des, Control& u_des) const;
  // Thesis Eq. 2.5 weights.
  static StateMat DefaultQ();
  static ControlMat DefaultR();
};

}  // namespace fw::planner
