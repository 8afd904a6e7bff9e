// qp_kkt.h: normalised KKT residuals of a QP solution (used by qpsolve --kkt and the tests).
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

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

template <int NV, int NE, int NI>
Residuals Compute(const fw::qp::Problem<NV, NE, NI>& p, const Eigen::VectorXd& x, const Eigen::VectorXd& y,
                  const Eigen::VectorXd& z, const Eigen::VectorXd& zb) {
  const int n = p.n, me = p.me, mi = p.mi;
  Eigen::MatrixXd G = p.G.topLeftCorner(n, n);
  G.triangularView<Eigen::StrictlyUpper>() = G.transpose();  // the solver reads the lower part
  const Eigen::MatrixXd CE = p.CE.topLeftCorner(me, n);
  const Eigen::MatrixXd CI = p.CI.topLeftCorner(mi, n);
  const Eigen::VectorXd Gx = G * x;
  const Eigen::VectorXd CEy = CE.transpose() * y;
  const Eigen::VectorXd CIz = CI.transpose() * z;
  const Eigen::VectorXd grad = Gx + p.g.head(n) - CEy - CIz - zb;
  auto inf = [](const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; };
  Residuals k;
  k.stationarity = inf(grad) / (1.0 + std::max({inf(Gx), inf(p.g.head(n)), inf(CEy), inf(CIz), inf(zb)}));
  const double xs = inf(x);
  double scale = 1.0;
  double viol = 0.0;
  for (int i = 0; i < me; ++i) {
    const double s = 1.0 + std::max(CE.row(i).cwiseAbs().maxCoeff() * xs, std::abs(p.ce[i]));
    viol = std::max(viol, std::abs(CE.row(i).dot(x) + p.ce[i]) / s);
  }
  double compl_ = 0.0;
  for (int i = 0; i < mi; ++i) {
    const double s = 1.0 + std::max(CI.row(i).cwiseAbs().maxCoeff() * xs, std::abs(p.ci[i]));
    scale = std::max(scale, s);
    const double slack = CI.row(i).dot(x) + p.ci[i];
    viol = std::max(viol, -slack / s);
    compl_ = std::max(compl_, std::abs(z[i] * slack) / s);
  }
  for (int j = 0; j < n; ++j) {
    const double s = 1.0 + std::max(xs, std::max(std::isfinite(p.lower[j]) ? std::abs(p.lower[j]) : 0.0,
                                                 std::isfinite(p.upper[j]) ? std::abs(p.upper[j]) : 0.0));
    if (std::isfinite(p.lower[j])) {
      viol = std::max(viol, (p.lower[j] - x[j]) / s);
      if (zb[j] > 0) compl_ = std::max(compl_, zb[j] * (x[j] - p.lower[j]) / s);
    }
    if (std::isfinite(p.upper[j])) {
      viol = std::max(viol, (x[j] - p.upper[j]) / s);
      if (zb[j] < 0) compl_ = std::max(compl_, -zb[j] * (p.upper[j] - x[j]) / s);
    }
  }
  k.primal = std::max(0.0, viol);
  const double zs = 1.0 + std::max(inf(z), inf(zb));
  double dual = 0.0;
  for (int i = 0; i < mi; ++i) dual = std::max(dual, -z[i]);
  for (int j = 0; j < n; ++j) {
    if (zb[j] > 0 && !std::isfinite(p.lower[j])) dual = std::max(dual, zb[j]);
    if (zb[j] < 0 && !std::isfinite(p.upper[j])) dual = std::max(dual, -zb[j]);
  }
  k.dual = dual / zs;
  k.complementarity = compl_ / zs;
  return k;
}

template <int NV, int NE, int NI>
Residuals Compute(const fw::qp::Problem<NV, NE, NI>& p, const fw::qp::Result<NV, NE, NI>& r) {
  return Compute(p, Eigen::VectorXd(r.x.head(p.n)), Eigen::VectorXd(r.y.head(p.me)),
                 Eigen::VectorXd(r.z.head(p.mi)), Eigen::VectorXd(r.z_bound.head(p.n)));
}

}  // namespace qp_kkt
