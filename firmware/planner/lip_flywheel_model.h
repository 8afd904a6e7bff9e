// lip_flywheel_model.h: one plane of the Linear Inverted Pendulum with Flywheel (LIPFM, Eq. 5.5).
#pragma once

#include "firmware/core/types.h"
#include "firmware/robot/robot_constants.h"

namespace fw::planner {

// State X = (x, theta, xd, thetad): CoM position along the plane's axis [m], flywheel angle from
// vertical [rad] and their rates. Control u = (p, tau): CoP along the axis [m] and flywheel
// torque at the CoM [N m]. Discrete dynamics exactly as Eq. 5.5:
//   A = [1 0 dt 0; 0 1 0 dt; g dt/z 0 1 0; 0 0 0 1],  B = [0 0; 0 0; -g dt/z dt/(m z); 0 dt/I].
// The sagittal and coronal planes are two instances (axis 0 and 1, inertia I_s and I_c).
struct LipFlywheelModel {
  static constexpr int kNx = 4;
  static constexpr int kNu = 2;
  static constexpr bool kLinear = true;
  using State = Vec<kNx>;
  using Control = Vec<kNu>;
  using StateMat = Mat<kNx, kNx>;
  using InputMat = Mat<kNx, kNu>;
  using ControlMat = Mat<kNu, kNu>;
  using GainMat = Mat<kNu, kNx>;

  // Defaults: thesis 5.3.2 (m = 97 kg, z = 0.85 m, coronal inertia I_c = 23 kg m^2, dt = 0.01 s).
  double mass_kg = 97.0;
  double com_height_m = 0.85;
  double inertia_kgm2 = 23.0;
  double gravity_mps2 = robot::kGravity_mps2;
  double dt_s = 0.01;
  int axis = 1;  // which world axis the plane tracks: 0 = x (sagittal), 1 = y (coronal)

  StateMat A() const;
  InputMat B() const;
  State Step(const State& x, const Control& u) const { return A() * x + B() * u; }
  void Linearize(const State& x, const Control& u, StateMat& fx, InputMat& fu) const;
  void ContractSecondOrder(const State& x, const Control& u, const State& lambda, StateMat& hxx,
                           GainMat& hux, ControlMat& huu) const;
  bool StateAdmissible(const State& x) const { return x.allFinite(); }
  // CoM at rest above the reference CoP component of `axis`, flywheel upright, zero torque.
  void Desired(const Vec2& cop_xy_m, double com_z_m, State& x_des, Control& u_des) const;
  // Thesis 5.3.2: Q = diag(10, 0.01, 1, 0.01), R = diag(1000, 0.01).
  static StateMat DefaultQ();
  static ControlMat DefaultR();
};

}  // namespace fw::planner
