// qp_test_support.h: KKT residuals and random problem generators shared by the QP solver tests.
//
// The generators run on dynamic Eigen types in qp_test_support.cc, compiled once; the templates
// here only copy into a Problem of the test's capacity (element loops), so that each test file
// and capacity does not compile the dense algebra again (build time, issue 23).
#pragma once

#include <random>

#include <Eigen/Core>

#include "firmware/qp/qp_problem.h"
#include "firmware/qp/qp_result.h"
#include "tools/qpsolve/qp_kkt.h"

namespace qp_test {

// KKT residuals are computed by the same code qpsolve prints (tools/qpsolve/qp_kkt.h).
using Kkt = qp_kkt::Residuals;
template <int NV, int NE, int NI>
Kkt ComputeKkt(const fw::qp::Problem<NV, NE, NI>& p, const fw::qp::Result<NV, NE, NI>& r) {
  return qp_kkt::Compute(p, r);
}

// Symmetric positive definite n x n matrix with eigenvalues log-spaced in [1, cond], scaled by s.
Eigen::MatrixXd RandomSpd(std::mt19937_64& rng, int n, double cond, double s = 1.0);

// A problem with a known optimum x*: random G (condition cond), random CE, CI; an active set of
// n_active inequalities with positive multipliers (some zero when degenerate), duplicated active
// rows, weakly active rows (zero slack, zero multiplier) and inactive rows with positive slack.
struct KnownOptimum {
  Eigen::VectorXd x;
  double objective = 0.0;
};

// The generator on dense storage (lower = -inf, upper = +inf where unbounded).
KnownOptimum MakeKnownDense(std::mt19937_64& rng, int n, int me, int mi, double cond, bool degenerate,
                            bool with_bounds, qp_kkt::DenseQp* p);

template <int NV, int NE, int NI>
KnownOptimum MakeKnownProblem(std::mt19937_64& rng, int n, int me, int mi, double cond, bool degenerate,
                              bool with_bounds, fw::qp::Problem<NV, NE, NI>* p) {
  qp_kkt::DenseQp d;
  const KnownOptimum k = MakeKnownDense(rng, n, me, mi, cond, degenerate, with_bounds, &d);
  p->Clear(n, me, mi);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) p->G(i, j) = d.G(i, j);
    p->g[j] = d.g[j];
    p->lower[j] = d.lower[j];
    p->upper[j] = d.upper[j];
  }
  for (int i = 0; i < me; ++i) {
    for (int j = 0; j < n; ++j) p->CE(i, j) = d.CE(i, j);
    p->ce[i] = d.ce[i];
  }
  for (int i = 0; i < mi; ++i) {
    for (int j = 0; j < n; ++j) p->CI(i, j) = d.CI(i, j);
    p->ci[i] = d.ci[i];
  }
  return k;
}

}  // namespace qp_test
