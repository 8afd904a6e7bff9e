// qp_test_support.h: KKT residuals and random problem generators shared by the QP solver tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "firmware/qp/qp_problem.h"
#include "firmware/qp/qp_result.h"

namespace qp_test {

// Normalised KKT residuals of (x, y, z, z_bound) for a problem (dimensionless):
//   stationarity   |Gx + g - CE'y - CI'z - z_bound|_inf / (1 + max of the terms' inf-norms)
//   primal         worst equality / inequality / bound violation / (1 + max(|row||x|, |offset|))
//   dual           worst sign violation of z (< 0) and z_bound (wrong side) / (1 + |z|_inf)
//   complementarity max |multiplier * slack| / ((1 + |mult|_inf)(1 + max constraint scale))
struct Kkt {
  double stationarity = 0, primal = 0, dual = 0, complementarity = 0;
  double Max() const { return std::max({stationarity, primal, dual, complementarity}); }
};

template <int NV, int NE, int NI>
Kkt ComputeKkt(const fw::qp::Problem<NV, NE, NI>& p, const Eigen::VectorXd& x, const Eigen::VectorXd& y,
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
  Kkt k;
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
Kkt ComputeKkt(const fw::qp::Problem<NV, NE, NI>& p, const fw::qp::Result<NV, NE, NI>& r) {
  return ComputeKkt(p, Eigen::VectorXd(r.x.head(p.n)), Eigen::VectorXd(r.y.head(p.me)),
                    Eigen::VectorXd(r.z.head(p.mi)), Eigen::VectorXd(r.z_bound.head(p.n)));
}

// Symmetric positive definite n x n matrix with eigenvalues log-spaced in [1, cond], scaled by s.
inline Eigen::MatrixXd RandomSpd(std::mt19937_64& rng, int n, double cond, double s = 1.0) {
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = N(rng);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  const Eigen::MatrixXd Q = qr.householderQ();
  Eigen::VectorXd ev(n);
  for (int i = 0; i < n; ++i) ev[i] = s * std::pow(cond, n > 1 ? double(i) / (n - 1) : 0.0);
  Eigen::MatrixXd G = Q * ev.asDiagonal() * Q.transpose();
  return 0.5 * (G + G.transpose());
}

// A problem with a known optimum x*: random G (condition cond), random CE, CI; an active set of
// n_active inequalities with positive multipliers (some zero when degenerate), duplicated active
// rows, weakly active rows (zero slack, zero multiplier) and inactive rows with positive slack.
struct KnownOptimum {
  Eigen::VectorXd x;
  double objective = 0.0;
};

template <int NV, int NE, int NI>
KnownOptimum MakeKnownProblem(std::mt19937_64& rng, int n, int me, int mi, double cond, bool degenerate,
                              bool with_bounds, fw::qp::Problem<NV, NE, NI>* p) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  p->Clear(n, me, mi);
  const Eigen::MatrixXd G = RandomSpd(rng, n, cond, std::pow(10.0, 2.0 * U(rng) - 1.0));
  p->G.topLeftCorner(n, n) = G;
  Eigen::VectorXd xs(n);
  for (int j = 0; j < n; ++j) xs[j] = 3.0 * N(rng);
  Eigen::VectorXd grad = G * xs;  // = -g + CE'y + CI'z + zb at the optimum
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < me; ++i) {
    for (int j = 0; j < n; ++j) p->CE(i, j) = N(rng);
    p->ce[i] = -p->CE.row(i).head(n).dot(xs);
    rhs += p->CE.row(i).head(n).transpose() * N(rng);
  }
  // Active inequalities: up to n - me with random multipliers (some zero when degenerate);
  // weakly active rows (zero slack, zero multiplier); inactive rows with positive slack; and
  // duplicated rows, a scaled copy of an earlier row with its slack scaled alike.
  const int max_active = std::max(0, n - me);
  int active = 0;
  std::vector<double> slacks(mi, 0.0);
  for (int i = 0; i < mi; ++i) {
    const double kind = U(rng);
    double slack = 0.0, mult = 0.0;
    if (degenerate && i > 0 && kind < 0.1) {
      const int src = std::min(i - 1, static_cast<int>(U(rng) * i));
      const double a = 0.5 + U(rng);
      p->CI.row(i).head(n) = a * p->CI.row(src).head(n);
      slack = a * slacks[src];
    } else {
      for (int j = 0; j < n; ++j) p->CI(i, j) = N(rng);
      if (active < max_active && kind < 0.55) {
        ++active;
        mult = (degenerate && U(rng) < 0.2) ? 0.0 : std::pow(10.0, 3.0 * U(rng) - 1.5);
      } else if (degenerate && kind < 0.65) {
        slack = 0.0;
      } else {
        slack = std::pow(10.0, 2.0 * U(rng) - 1.0);
      }
    }
    slacks[i] = slack;
    p->ci[i] = -p->CI.row(i).head(n).dot(xs) + slack;
    rhs += p->CI.row(i).head(n).transpose() * mult;
  }
  if (with_bounds) {
    for (int j = 0; j < n; ++j) {
      const double kind = U(rng);
      if (kind < 0.15) {
        p->lower[j] = xs[j];
        const double m = std::pow(10.0, 2.0 * U(rng) - 1.0);
        rhs[j] += m;
      } else if (kind < 0.3) {
        p->upper[j] = xs[j];
        const double m = std::pow(10.0, 2.0 * U(rng) - 1.0);
        rhs[j] -= m;
      } else if (kind < 0.6) {
        p->lower[j] = xs[j] - 1.0 - U(rng);
        p->upper[j] = xs[j] + 1.0 + U(rng);
      }
    }
  }
  p->g.head(n) = rhs - grad;
  KnownOptimum k;
  k.x = xs;
  k.objective = 0.5 * xs.dot(G * xs) + p->g.head(n).dot(xs);
  return k;
}

}  // namespace qp_test
