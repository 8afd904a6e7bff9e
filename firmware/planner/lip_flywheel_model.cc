// lip_flywheel_model.cc: LIPFM matrices of Eq. 5.5.
#include "firmware/planner/lip_flywheel_model.h"

namespace fw::planner {

LipFlywheelModel::StateMat LipFlywheelModel::A() const {
  StateMat a = StateMat::Identity();
  a(0, 2) = dt_s;
  a(1, 3) = dt_s;
  a(2, 0) = gravity_mps2 * dt_s / com_height_m;
  return a;
}

LipFlywheelModel::InputMat LipFlywheelModel::B() const {
  InputMat b = InputMat::Zero();
  b(2, 0) = -gravity_mps2 * dt_s / com_height_m;
  b(2, 1) = dt_s / (mass_kg * com_height_m);
  b(3, 1) = dt_s / inertia_kgm2;
  return b;
}

void LipFlywheelModel::Linearize(const State&, const Control&, StateMat& fx,
                                 InputMat& fu) const {
  fx = A();
  fu = B();
}

void LipFlywheelModel::ContractSecondOrder(const State&, const Control&, const State&,
                                           StateMat& hxx, GainMat& hux, ControlMat& huu) const {
  hxx.setZero();
  hux.setZero();
  huu.setZero();
}

void LipFlywheelModel::Desired(const Vec2& cop_xy_m, double, State& x_des,
                               Control& u_des) const {
  const double c = cop_xy_m(axis == 0 ? 0 : 1);
  x_des << c, 0.0, 0.0, 0.0;
  u_des << c, 0.0;
}

LipFlywheelModel::StateMat LipFlywheelModel::DefaultQ() {
  StateMat q = StateMat::Zero();
  q.diagonal() << 10.0, 0.01, 1.0, 0.01;
  return q;
}

LipFlywheelModel::ControlMat LipFlywheelModel::DefaultR() {
  ControlMat r = ControlMat::Zero();
  r.diagonal() << 1000.0, 0.01;
  return r;
}

}  // namespace fw::planner
