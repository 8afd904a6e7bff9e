// quadratic_cost.h: the one-step tracking cost of thesis Eq. 2.4 with the model's default weights.
#pragma once

#include "firmware/core/types.h"

namespace fw::planner {

// L(X, u) = 0.5 (X - X*)' Q (X - X*) + 0.5 (u - u*)' R (u - u*)   (Eq. 2.4)
// Q positive semi-definite, R positive definite; defaults are the model's (Eq. 2.5 for the
// point mass, the 5.3.2 weights for the flywheel model).
template <class Model>
struct QuadraticCost {
  typename Model::StateMat q = Model::DefaultQ();
  typename Model::ControlMat r = Model::DefaultR();

  double Stage(const typename Model::State& x, const typename Model::State& x_des,
               const typename Model::Control& u, const typename Model::Control& u_des) const {
    const typename Model::State dx = x - x_des;
    const typename Model::Control du = u - u_des;
    return 0.5 * dx.dot(q * dx) + 0.5 * du.dot(r * du);
  }
};

}  // namespace fw::planner
