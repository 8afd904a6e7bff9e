// lipm_riccati_test.cc: the LIPM variant of the DDP planner converges in one iteration to the
// solution of the same finite-horizon LQ problem computed two independent ways: a textbook
// affine Riccati recursion and a dense condensed least-squares solve (tolerance 1e-9).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <memory>

#include "firmware/planner/com_planner.h"
#include "tests/firmware/planner/plan_fixtures.h"

namespace {

using fw::planner::LipmModel;
using fw::planner::LipmPlanner;

struct RiccatiOracle {
  std::vector<LipmModel::State> x;
  std::vector<LipmModel::Control> u;
  std::vector<LipmModel::StateMat> s;  // value Hessian S_t
  std::vector<LipmModel::State> sv;    // value linear term s_t (V = 0.5 x'Sx + s'x + c)
  std::vector<LipmModel::GainMat> k;
};

// Finite-horizon LQ tracking: min sum_t 0.5|x-x*|_Q^2 + 0.5|u-u*|_R^2 + 0.5|x_N-x*_N|_P^2,
// solved in absolute coordinates with the affine Riccati recursion (not around a trajectory).
RiccatiOracle SolveRiccati(const LipmModel& m, const fw::planner::QuadraticCost<LipmModel>& c,
                           const LipmPlanner::Plan& plan, const LipmModel::StateMat& p_end,
                           const LipmModel::State& x0) {
  const int n = plan.n_knots;
  LipmModel::StateMat a;
  LipmModel::InputMat b;
  m.Linearize(x0, LipmModel::Control::Zero(), a, b);
  RiccatiOracle o;
  o.s.resize(n + 1);
  o.sv.resize(n + 1);
  o.k.resize(n);
  std::vector<LipmModel::Control> kff(n);
  o.s[n] = p_end;
  o.sv[n] = -p_end * plan.x_des[n];
  for (int t = n - 1; t >= 0; --t) {
    const LipmModel::ControlMat quu = c.r + b.transpose() * o.s[t + 1] * b;
    const LipmModel::GainMat qux = b.transpose() * o.s[t + 1] * a;
    const LipmModel::Control qu = -c.r * plan.u_des[t] + b.transpose() * o.sv[t + 1];
    const LipmModel::State qx = -c.q * plan.x_des[t] + a.transpose() * o.sv[t + 1];
    const Eigen::Matrix2d quu_inv = quu.inverse();
    o.k[t] = quu_inv * qux;
    kff[t] = quu_inv * qu;
    o.s[t] = c.q + a.transpose() * o.s[t + 1] * a - qux.transpose() * quu_inv * qux;
    o.sv[t] = qx - qux.transpose() * quu_inv * qu;
  }
  o.x.resize(n + 1);
  o.u.resize(n);
  o.x[0] = x0;
  for (int t = 0; t < n; ++t) {
    o.u[t] = -o.k[t] * o.x[t] - kff[t];
    o.x[t + 1] = a * o.x[t] + b * o.u[t];
  }
  return o;
}

class LipmRiccati : public ::testing::Test {
 protected:
  void SetUp() override {
    planner = std::make_unique<LipmPlanner>();
    plan = std::make_unique<LipmPlanner::Plan>();
    x0 << 0.03, -0.05, 0.2, 0.35;
  }
  std::unique_ptr<LipmPlanner> planner;
  std::unique_ptr<LipmPlanner::Plan> plan;
  LipmModel::State x0;
};

TEST_F(LipmRiccati, OneIterationEqualsAffineRiccatiSolution) {
  fw::planner::DdpReport report;
  ASSERT_EQ(planner->MakePlan(planner_test::ThreeStepWalk(), x0, *plan, &report), fw::Status::kOk);
  EXPECT_EQ(report.iterations, 1);  // one backward + forward pass, then stop
  EXPECT_EQ(report.regularisation_increases, 0);
  const RiccatiOracle o =
      SolveRiccati(planner->model, planner->cost, *plan, planner->ddp().terminal_p(), x0);
  const int n = plan->n_knots;
  ASSERT_EQ(n, 300);
  double ex = 0, eu = 0, es = 0, ek = 0, ev = 0;
  for (int t = 0; t <= n; ++t) {
    ex = std::max(ex, (plan->x[t] - o.x[t]).cwiseAbs().maxCoeff());
    es = std::max(es, (plan->vxx[t] - o.s[t]).cwiseAbs().maxCoeff() / o.s[t].norm());
    // DDP's V_x is the gradient at the nominal: S x + s.
    const LipmModel::State grad = o.s[t] * o.x[t] + o.sv[t];
    ev = std::max(ev, (plan->vx[t] - grad).cwiseAbs().maxCoeff() / (1.0 + grad.norm()));
    if (t < n) {
      eu = std::max(eu, (plan->u[t] - o.u[t]).cwiseAbs().maxCoeff());
      ek = std::max(ek, (plan->k[t] - o.k[t]).cwiseAbs().maxCoeff() / o.k[t].norm());
    }
  }
  EXPECT_LT(ex, 1e-9) << "state [m, m/s]";
  EXPECT_LT(eu, 1e-9) << "CoP [m]";
  EXPECT_LT(es, 1e-9) << "V_xx relative";
  EXPECT_LT(ek, 1e-9) << "K relative";
  EXPECT_LT(ev, 1e-9) << "V_x relative";
  // The cost-to-go at X0 equals the oracle's optimal cost.
  double j = 0.0;
  for (int t = 0; t < n; ++t) {
    j += planner->cost.Stage(o.x[t], plan->x_des[t], o.u[t], plan->u_des[t]);
  }
  const LipmModel::State dn = o.x[n] - plan->x_des[n];
  j += 0.5 * dn.dot(planner->ddp().terminal_p() * dn);
  EXPECT_NEAR(plan->v0[0], j, 1e-9 * j);
}

TEST_F(LipmRiccati, ShortHorizonEqualsDenseCondensedLeastSquares) {
  // Horizon 1.0 s with a touchdown at 0.6 s: 100 knots, 200 CoP unknowns.
  const auto request = planner_test::ThreeStepWalk(0.6, 1.0);
  ASSERT_EQ(planner->MakePlan(request, x0, *plan), fw::Status::kOk);
  const int n = plan->n_knots;
  ASSERT_EQ(n, 100);
  LipmModel::StateMat a;
  LipmModel::InputMat b;
  planner->model.Linearize(x0, LipmModel::Control::Zero(), a, b);
  // x_t = a^t x0 + sum_{j<t} a^{t-1-j} b u_j  ->  X = F x0 + G U.
  Eigen::MatrixXd f((n + 1) * 4, 4), g = Eigen::MatrixXd::Zero((n + 1) * 4, n * 2);
  Eigen::Matrix4d at = Eigen::Matrix4d::Identity();
  for (int t = 0; t <= n; ++t) {
    f.block(4 * t, 0, 4, 4) = at;
    at = a * at;
  }
  for (int t = 1; t <= n; ++t) {
    for (int j = 0; j < t; ++j) {
      g.block(4 * t, 2 * j, 4, 2) = f.block(4 * (t - 1 - j), 0, 4, 4) * b;
    }
  }
  Eigen::MatrixXd wq = Eigen::MatrixXd::Zero((n + 1) * 4, (n + 1) * 4);
  Eigen::MatrixXd wr = Eigen::MatrixXd::Zero(n * 2, n * 2);
  Eigen::VectorXd xs((n + 1) * 4), us(n * 2);
  for (int t = 0; t <= n; ++t) {
    wq.block(4 * t, 4 * t, 4, 4) = t < n ? planner->cost.q : planner->ddp().terminal_p();
    xs.segment(4 * t, 4) = plan->x_des[t];
  }
  for (int t = 0; t < n; ++t) {
    wr.block(2 * t, 2 * t, 2, 2) = planner->cost.r;
    us.segment(2 * t, 2) = plan->u_des[t];
  }
  const Eigen::MatrixXd h = g.transpose() * wq * g + wr;
  const Eigen::VectorXd rhs = g.transpose() * wq * (xs - f * x0) + wr * us;
  const Eigen::VectorXd u_opt = h.ldlt().solve(rhs);
  double eu = 0.0;
  for (int t = 0; t < n; ++t) {
    eu = std::max(eu, (plan->u[t] - u_opt.segment(2 * t, 2)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(eu, 1e-9) << "CoP [m]";
}

}  // namespace
