// qp_kkt.h: normalised KKT residuals of a QP solution (used by qpsolve --kkt and the tests).
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "firmware/qp/qp_problem.h"
#include "firmware/qp/qp_result.h"

namespace qp_kkt {

// Normalised KKT residuals of (x, y, z, z_bound) for a problem (dimensionless):
//   stationarity   |Gx + g - CE'y - CI'z - z_bound|_inf / (1 + max of the terms' inf-norms)
//   primal         worst equality / inequality / bound violation / (1 + max(|row||x|, |offset|))
//   dual           worst sign violation of z (< 0) and z_bound (on a side without a bound)
//                  / (1 + max(|z|_inf, |z_bound|_inf))
//   complementarity max |multiplier * slack| / (row scale (1 + max(|z|_inf, |z_bound|_inf))),
//                  row scale = 1 + max(|row|_inf |x|_inf, |offset|) as for primal
struct Residuals {
  double stationarity = 0, primal = 0, dual = 0, complementarity = 0;
  double Max() const { return std::max({stationarity, primal, dual, complementarity}); }
};

// The leading blocks of a Problem in dynamic storage (G with both triangles, from its lower one).
struct DenseQp {
  Eigen::MatrixXd G, CE, CI;
  Eigen::VectorXd g, ce, ci, lower, upper;
};

// Residuals of (x, y, z, zb) for a dense problem; compiled once, in qp_kkt.cc.
Residuals ComputeDense(const DenseQp& p, const Eigen::VectorXd& x, const Eigen::VectorXd& y,
                       const Eigen::VectorXd& z, const Eigen::VectorXd& zb);

// Copies the sizes in use of p (element by element: cheap to compile at every capacity).
template <int NV, int NE, int NI>
DenseQp ToDense(const fw::qp::Problem<NV, NE, NI>& p) {
  const int n = p.n, me = p.me, mi = p.mi;
  DenseQp d;
  d.G.resize(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = j; i < n; ++i) d.G(i, j) = d.G(j, i) = p.G(i, j);  // the solver reads the lower part
  }
  d.g.resize(n);
  d.lower.resize(n);
  d.upper.resize(n);
  for (int j = 0; j < n; ++j) {
    d.g[j] = p.g[j];
    d.lower[j] = p.lower[j];
    d.upper[j] = p.upper[j];
  }
  d.CE.resize(me, n);
  d.ce.resize(me);
  for (int i = 0; i < me; ++i) {
    for (int j = 0; j < n; ++j) d.CE(i, j) = p.CE(i, j);
    d.ce[i] = p.ce[i];
  }
  d.CI.resize(mi, n);
  d.ci.resize(mi);
  for (int i = 0; i < mi; ++i) {
    for (int j = 0; j < n; ++j) d.CI(i, j) = p.CI(i, j);
    d.ci[i] = p.ci[i];
  }
  return d;
}

template <int NV, int NE, int NI>
Residuals Compute(const fw::qp::Problem<NV, NE, NI>& p, const Eigen::VectorXd& x, const Eigen::VectorXd& y,
                  const Eigen::VectorXd& z, const Eigen::VectorXd& zb) {
  return ComputeDense(ToDense(p), x, y, z, zb);
}

template <int NV, int NE, int NI>
Residuals Compute(const fw::qp::Problem<NV, NE, NI>& p, const fw::qp::Result<NV, NE, NI>& r) {
  auto head = [](const auto& v, int k) {
    Eigen::VectorXd out(k);
    for (int i = 0; i < k; ++i) out[i] = v[i];
    return out;
  };
  return ComputeDense(ToDense(p), head(r.x, p.n), head(r.y, p.me), head(r.z, p.mi), head(r.z_bound, p.n));
}

}  // namespace qp_kkt
