// qp_test_support.cc: the random problem generators of qp_test_support.h on dynamic Eigen types.
#include "tests/firmware/qp/qp_test_support.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>

namespace qp_test {

Eigen::MatrixXd RandomSpd(std::mt19937_64& rng, int n, double cond, double s) {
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

KnownOptimum MakeKnownDense(std::mt19937_64& rng, int n, int me, int mi, double cond, bool degenerate,
                            bool with_bounds, qp_kkt::DenseQp* p) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  p->CE = Eigen::MatrixXd::Zero(me, n);
  p->ce = Eigen::VectorXd::Zero(me);
  p->CI = Eigen::MatrixXd::Zero(mi, n);
  p->ci = Eigen::VectorXd::Zero(mi);
  p->lower = Eigen::VectorXd::Constant(n, -kInf);
  p->upper = Eigen::VectorXd::Constant(n, kInf);
  p->G = RandomSpd(rng, n, cond, std::pow(10.0, 2.0 * U(rng) - 1.0));
  const Eigen::MatrixXd& G = p->G;
  Eigen::VectorXd xs(n);
  for (int j = 0; j < n; ++j) xs[j] = 3.0 * N(rng);
  Eigen::VectorXd grad = G * xs;  // = -g + CE'y + CI'z + zb at the optimum
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < me; ++i) {
    for (int j = 0; j < n; ++j) p->CE(i, j) = N(rng);
    p->ce[i] = -p->CE.row(i).dot(xs);
    rhs += p->CE.row(i).transpose() * N(rng);
  }
  // Active inequalities: up to n - me (less active bounds) with random multipliers (some zero when degenerate);
  // weakly active rows (zero slack, zero multiplier); inactive rows with positive slack; and
  // duplicated rows, a scaled copy of an earlier row with its slack scaled alike.
  const int max_active = std::max(0, n - me);
  int active = 0;
  std::vector<double> slacks(mi, 0.0);
  // Bounds first (an active bound counts towards the n - me independent actives).
  if (with_bounds) {
    for (int j = 0; j < n; ++j) {
      const double kind = U(rng);
      if (kind < 0.15 && active < max_active) {
        ++active;
        p->lower[j] = xs[j];
        const double m = std::pow(10.0, 2.0 * U(rng) - 1.0);
        rhs[j] += m;
      } else if (kind < 0.3 && active < max_active) {
        ++active;
        p->upper[j] = xs[j];
        const double m = std::pow(10.0, 2.0 * U(rng) - 1.0);
        rhs[j] -= m;
      } else if (kind < 0.6) {
        p->lower[j] = xs[j] - 1.0 - U(rng);
        p->upper[j] = xs[j] + 1.0 + U(rng);
      }
    }
  }
  for (int i = 0; i < mi; ++i) {
    const double kind = U(rng);
    double slack = 0.0, mult = 0.0;
    if (degenerate && i > 0 && kind < 0.1) {
      const int src = std::min(i - 1, static_cast<int>(U(rng) * i));
      const double a = 0.5 + U(rng);
      p->CI.row(i) = a * p->CI.row(src);
      slack = a * slacks[static_cast<std::size_t>(src)];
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
    slacks[static_cast<std::size_t>(i)] = slack;
    p->ci[i] = -p->CI.row(i).dot(xs) + slack;
    rhs += p->CI.row(i).transpose() * mult;
  }
  p->g = rhs - grad;
  KnownOptimum k;
  k.x = xs;
  k.objective = 0.5 * xs.dot(G * xs) + p->g.dot(xs);
  return k;
}

}  // namespace qp_test
