// qp_convexity.h: the checks qpsolve makes around the firmware solver, which assumes a convex
// problem: the curvature of Q (an indefinite Q has saddle points the solver would report as
// optima once regularised), and whether an iteration limit of the regularised path is in truth
// an objective without a lower bound.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "firmware/qp/qp_problem.h"

namespace qp_convexity {

struct Curvature {
  double min_eigenvalue = 0.0;
  double max_eigenvalue = 0.0;
  int min_direction_variable = 0;  // the variable with the largest weight in the lowest eigenvector
  // Indefinite: the smallest eigenvalue is below -kRelativeTolerance * max(1, |largest|).
  // (A rounding-level negative eigenvalue of a semi-definite Q is about 1e-16 relative.)
  static constexpr double kRelativeTolerance = 1e-10;
  bool Indefinite() const { return min_eigenvalue < -kRelativeTolerance * std::max(1.0, std::abs(max_eigenvalue)); }
};

// Eigenvalues of the symmetric G (its lower triangle, as the solver reads it).
template <int NV, int NE, int NI>
Curvature HessianCurvature(const fw::qp::Problem<NV, NE, NI>& p) {
  Eigen::MatrixXd g = p.G.topLeftCorner(p.n, p.n);
  g.template triangularView<Eigen::StrictlyUpper>() = g.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(g);
  Curvature c;
  c.min_eigenvalue = eig.eigenvalues()(0);
  c.max_eigenvalue = eig.eigenvalues()(p.n - 1);
  eig.eigenvectors().col(0).cwiseAbs().maxCoeff(&c.min_direction_variable);
  return c;
}

// The problem with every variable also boxed to [-box, box] (its own bounds kept where tighter).
template <int NV, int NE, int NI>
void BoxVariables(const fw::qp::Problem<NV, NE, NI>& p, double box, fw::qp::Problem<NV, NE, NI>* out) {
  *out = p;
  for (int j = 0; j < p.n; ++j) {
    out->lower[j] = std::max(p.lower[j], -box);
    out->upper[j] = std::min(p.upper[j], box);
  }
}

// Index of a variable that sits on the box [-box, box] where the original problem has no bound
// at that side, or -1.
template <int NV, int NE, int NI, class X>
int OnTheBox(const fw::qp::Problem<NV, NE, NI>& original, const X& x, double box) {
  for (int j = 0; j < original.n; ++j) {
    if (x[j] <= -0.999 * box && original.lower[j] < -box) return j;
    if (x[j] >= 0.999 * box && original.upper[j] > box) return j;
  }
  return -1;
}

}  // namespace qp_convexity
