// qp_kkt.cc: the dense KKT residuals of qp_kkt.h, compiled once (the templates only copy).
#include "tools/qpsolve/qp_kkt.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace qp_kkt {

Residuals ComputeDense(const DenseQp& p, const Eigen::VectorXd& x, const Eigen::VectorXd& y,
                       const Eigen::VectorXd& z, const Eigen::VectorXd& zb) {
  const int n = static_cast<int>(p.g.size()), me = static_cast<int>(p.ce.size()), mi = static_cast<int>(p.ci.size());
  const Eigen::MatrixXd& G = p.G;
  const Eigen::MatrixXd& CE = p.CE;
  const Eigen::MatrixXd& CI = p.CI;
  const Eigen::VectorXd Gx = G * x;
  const Eigen::VectorXd CEy = CE.transpose() * y;
  const Eigen::VectorXd CIz = CI.transpose() * z;
  const Eigen::VectorXd grad = Gx + p.g - CEy - CIz - zb;
  auto inf = [](const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; };
  Residuals k;
  k.stationarity = inf(grad) / (1.0 + std::max({inf(Gx), inf(p.g), inf(CEy), inf(CIz), inf(zb)}));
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

}  // namespace qp_kkt
