// lipm_model.cc: LIPM discrete dynamics and its (constant) Jacobians.
#include "firmware/planner/lipm_model.h"

namespace fw::planner {

LipmModel::State LipmModel::Step(const State& x, const Control& u) const {
  const double w2 = OmegaSquared();
  State next;
  next(0) = x(0) + dt_s * x(2);
  next(1) = x(1) + dt_s * x(3);
  next(2) = x(2) + dt_s * w2 * (x(0) - u(0));
  next(3) = x(3) + dt_s * w2 * (x(1) - u(1));
  return next;
}

void LipmModel::Linearize(const State&, const Control&, StateMat& fx, InputMat& fu) const {
  const double w2 = OmegaSquared();
  fx.setIdentity();
  fx(0, 2) = dt_s;
  fx(1, 3) = dt_s;
  fx(2, 0) = dt_s * w2;
  fx(3, 1) = dt_s * w2;
  fu.setZero();
  fu(2, 0) = -dt_s * w2;
  fu(3, 1) = -dt_s * w2;
}

void LipmModel::ContractSecondOrder(const State&, const Control&, const State&, StateMat& hxx,
                                    GainMat& hux, ControlMat& huu) const {
  hxx.setZero();
  hux.setZero();
  huu.setZero();
}

void LipmModel::Desired(const Vec2& cop_xy_m, double, State& x_des, Control& u_des) const {
  x_des << cop_xy_m(0), cop_xy_m(1), 0.0, 0.0;
  u_des << cop_xy_m(0), cop_xy_m(1);
}

LipmModel::StateMat LipmModel::DefaultQ() {
  StateMat q = StateMat::Zero();
  q.diagonal() << 1e-4, 1e-4, 1e-2, 1e-2;
  return q;
}

LipmModel::ControlMat LipmModel::DefaultR() { return ControlMat::Identity(); }

}  // namespace fw::planner
