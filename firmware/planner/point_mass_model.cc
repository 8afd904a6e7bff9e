// point_mass_model.cc: dynamics and analytical first/second derivatives of the Eq. 2.1 model.
#include "firmware/planner/point_mass_model.h"

namespace fw::planner {

PointMassModel::State PointMassModel::Step(const State& x, const Control& u) const {
  const double fz_over_mz = u(2) / (mass_kg * x(2));
  State next;
  next(0) = x(0) + dt_s * x(3);
  next(1) = x(1) + dt_s * x(4);
  next(2) = x(2) + dt_s * x(5);
  next(3) = x(3) + dt_s * (x(0) - u(0)) * fz_over_mz;
  next(4) = x(4) + dt_s * (x(1) - u(1)) * fz_over_mz;
  next(5) = x(5) + dt_s * (u(2) / mass_kg - gravity_mps2);
  return next;
}

void PointMassModel::Linearize(const State& x, const Control& u, StateMat& fx,
                               InputMat& fu) const {
  const double m = mass_kg;
  const double z = x(2);
  const double fz = u(2);
  const double dx = x(0) - u(0);
  const double dy = x(1) - u(1);
  fx.setIdentity();
  fx(0, 3) = dt_s;
  fx(1, 4) = dt_s;
  fx(2, 5) = dt_s;
  // d(xdd)/d(x, z) and d(ydd)/d(y, z)
  fx(3, 0) = dt_s * fz / (m * z);
  fx(3, 2) = -dt_s * dx * fz / (m * z * z);
  fx(4, 1) = dt_s * fz / (m * z);
  fx(4, 2) = -dt_s * dy * fz / (m * z * z);
  fu.setZero();
  fu(3, 0) = -dt_s * fz / (m * z);
  fu(3, 2) = dt_s * dx / (m * z);
  fu(4, 1) = -dt_s * fz / (m * z);
  fu(4, 2) = dt_s * dy / (m * z);
  fu(5, 2) = dt_s / m;
}

void PointMassModel::ValueProducts(const StateMat& fx, const InputMat& fu, const StateMat& v,
                                   StateMat& fxt_v_fx, GainMat& fut_v_fx,
                                   ControlMat& fut_v_fu) const {
  // Blocks: fx = [I, h I; Cd, I] with Cd = fx(3:5, 0:2) (row 5 zero), fu = [0; Dd].
  const double h = dt_s;
  const Mat3 cd = fx.block<3, 3>(3, 0);
  const Mat3 dd = fu.block<3, 3>(3, 0);
  const Mat3 v11 = v.block<3, 3>(0, 0);
  const Mat3 v12 = v.block<3, 3>(0, 3);
  const Mat3 v21 = v.block<3, 3>(3, 0);
  const Mat3 v22 = v.block<3, 3>(3, 3);
  // M = V fx
  const Mat3 m11 = v11 + v12 * cd;
  const Mat3 m12 = h * v11 + v12;
  const Mat3 m21 = v21 + v22 * cd;
  const Mat3 m22 = h * v21 + v22;
  // fx' M
  fxt_v_fx.block<3, 3>(0, 0) = m11 + cd.transpose() * m21;
  fxt_v_fx.block<3, 3>(0, 3) = m12 + cd.transpose() * m22;
  fxt_v_fx.block<3, 3>(3, 0) = h * m11 + m21;
  fxt_v_fx.block<3, 3>(3, 3) = h * m12 + m22;
  // fu' M = Dd' [M21 M22],  fu' V fu = Dd' V22 Dd
  fut_v_fx.block<3, 3>(0, 0) = dd.transpose() * m21;
  fut_v_fx.block<3, 3>(0, 3) = dd.transpose() * m22;
  fut_v_fu = dd.transpose() * v22 * dd;
}

namespace {

// Hessian of a_c = (c - pc) Fz / (m z) times dt*scale, accumulated into the blocks. c is the
// state index of the horizontal coordinate (0 or 1), pc the control index of its CoP (0 or 1).
void AccumulateAccelHessian(int c, double d, double z, double fz, double m, double s,
                            Mat<6, 6>& hxx, Mat<3, 6>& hux, Mat<3, 3>& huu) {
  // state-state: (c,z), (z,z)
  const double d_cz = -s * fz / (m * z * z);
  hxx(c, 2) += d_cz;
  hxx(2, c) += d_cz;
  hxx(2, 2) += s * 2.0 * d * fz / (m * z * z * z);
  // control-state: (pc,z), (Fz,c), (Fz,z)
  hux(c, 2) += s * fz / (m * z * z);
  hux(2, c) += s / (m * z);
  hux(2, 2) += -s * d / (m * z * z);
  // control-control: (pc,Fz)
  const double d_pf = -s / (m * z);
  huu(c, 2) += d_pf;
  huu(2, c) += d_pf;
}

}  // namespace

void PointMassModel::ContractSecondOrder(const State& x, const Control& u, const State& lambda,
                                         StateMat& hxx, GainMat& hux, ControlMat& huu) const {
  hxx.setZero();
  hux.setZero();
  huu.setZero();
  // Only components 3 and 4 (xd', yd') are nonlinear; component 5 is affine in Fz.
  AccumulateAccelHessian(0, x(0) - u(0), x(2), u(2), mass_kg, dt_s * lambda(3), hxx, hux, huu);
  AccumulateAccelHessian(1, x(1) - u(1), x(2), u(2), mass_kg, dt_s * lambda(4), hxx, hux, huu);
}

void PointMassModel::ComponentHessian(const State& x, const Control& u, int i, StateMat& hxx,
                                      GainMat& hux, ControlMat& huu) const {
  State unit = State::Zero();
  if (i >= 0 && i < kNx) unit(i) = 1.0;
  ContractSecondOrder(x, u, unit, hxx, hux, huu);
}

bool PointMassModel::StateAdmissible(const State& x) const {
  return x.allFinite() && x(2) >= min_height_m;
}

void PointMassModel::Desired(const Vec2& cop_xy_m, double com_z_m, State& x_des,
                             Control& u_des) const {
  x_des << cop_xy_m(0), cop_xy_m(1), com_z_m, 0.0, 0.0, 0.0;
  u_des << cop_xy_m(0), cop_xy_m(1), mass_kg * gravity_mps2;
}

PointMassModel::StateMat PointMassModel::DefaultQ() {
  StateMat q = StateMat::Zero();
  q.diagonal() << 1e-4, 1e-4, 10.0, 1e-2, 1e-2, 1e-2;  // Eq. 2.5
  return q;
}

PointMassModel::ControlMat PointMassModel::DefaultR() {
  ControlMat r = ControlMat::Zero();
  r.diagonal() << 1.0, 1.0, 1e-6;  // Eq. 2.5
  return r;
}

}  // namespace fw::planner
