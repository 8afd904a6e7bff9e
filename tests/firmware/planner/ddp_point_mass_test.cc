// ddp_point_mass_test.cc: DDP on the 3D point mass (Eq. 2.1): convergence, monotone cost,
// regularisation, iteration cap, V_x / V_xx against finite differences of the optimal
// cost-to-go, terrain heights, LQR initialisation, determinism and zero allocations.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>

#include "firmware/planner/com_planner.h"
#include "tests/firmware/planner/plan_fixtures.h"
#include "tests/support/alloc_counter.h"

namespace {

using fw::Status;
using fw::planner::DdpReport;
using fw::planner::PointMassModel;
using fw::planner::PointMassPlanner;

PointMassModel::State Standing() {
  PointMassModel::State x;
  x << 0.0, 0.0, 0.88, 0.0, 0.0, 0.0;
  return x;
}

class PointMassDdp : public ::testing::Test {
 protected:
  void SetUp() override {
    planner = std::make_unique<PointMassPlanner>();
    plan = std::make_unique<PointMassPlanner::Plan>();
  }
  // Optimal cost-to-go J*(x0) of the request, converged tightly.
  double OptimalCost(const fw::planner::PlanRequest& r, const PointMassModel::State& x0) {
    PointMassPlanner::Plan& p = *scratch;
    EXPECT_EQ(tight->MakePlan(r, x0, p), Status::kOk);
    return p.v0[0];
  }
  std::unique_ptr<PointMassPlanner> planner;
  std::unique_ptr<PointMassPlanner::Plan> plan;
  std::unique_ptr<PointMassPlanner> tight = std::make_unique<PointMassPlanner>();
  std::unique_ptr<PointMassPlanner::Plan> scratch = std::make_unique<PointMassPlanner::Plan>();
};

TEST_F(PointMassDdp, ThreeStepPlanConvergesWithMonotoneCost) {
  DdpReport rep;
  ASSERT_EQ(planner->MakePlan(planner_test::ThreeStepWalk(), Standing(), *plan, &rep),
            Status::kOk);
  EXPECT_TRUE(plan->valid);
  EXPECT_EQ(plan->n_knots, 300);
  EXPECT_GE(rep.iterations, 2);  // nonlinear: more than the one LQ step
  EXPECT_LT(rep.iterations, planner->config.max_iterations);
  ASSERT_GE(rep.history_size, 3);
  for (int i = 1; i < rep.history_size; ++i) {
    EXPECT_LE(rep.cost_history[i], rep.cost_history[i - 1]) << "iteration " << i;
  }
  // DDP improves substantially on the LQR-policy rollout (thesis Fig. 2.1: LQR vs DDP).
  EXPECT_LT(rep.cost_history[rep.history_size - 1], 0.5 * rep.cost_history[0]);
  // The returned cost-to-go at X0 is the cost of the returned trajectory.
  EXPECT_NEAR(plan->v0[0], rep.cost_history[rep.history_size - 1], 1e-12 * plan->v0[0]);
  EXPECT_NEAR(plan->v0[0], planner->ddp().TrajectoryCost(planner->cost, *plan), 1e-12);
  // The nominal obeys the dynamics and ends near the last footstep (0.9, -0.1).
  for (int t = 0; t < plan->n_knots; ++t) {
    ASSERT_LT((planner->model.Step(plan->x[t], plan->u[t]) - plan->x[t + 1]).norm(), 1e-12);
  }
  EXPECT_NEAR(plan->x[300](0), 0.9, 0.01);
  EXPECT_NEAR(plan->x[300](1), -0.1, 0.01);
}

TEST_F(PointMassDdp, LargeDisturbanceNeedsRegularisationAndStillDescends) {
  PointMassModel::State x0 = Standing();
  x0(4) = 6.0;  // 6 m/s sideways: V_x f_uu makes Q_uu indefinite without regularisation
  DdpReport rep;
  ASSERT_EQ(planner->MakePlan(planner_test::ThreeStepWalk(), x0, *plan, &rep), Status::kOk);
  EXPECT_GE(rep.regularisation_increases, 1);
  for (int i = 1; i < rep.history_size; ++i) {
    EXPECT_LE(rep.cost_history[i], rep.cost_history[i - 1]);
  }
}

TEST_F(PointMassDdp, IterationCapIsReportedWithAValidPlan) {
  planner->config.max_iterations = 1;
  DdpReport rep;
  EXPECT_EQ(planner->MakePlan(planner_test::ThreeStepWalk(), Standing(), *plan, &rep),
            Status::kIterationLimit);
  EXPECT_EQ(rep.iterations, 1);
  EXPECT_TRUE(plan->valid);
  PointMassModel::Control u;
  EXPECT_EQ(plan->Policy(0.5, plan->x[50], u), Status::kOk);
  EXPECT_TRUE(u.allFinite());
}

TEST_F(PointMassDdp, ValueDerivativesMatchFiniteDifferencesOfOptimalCostToGo) {
  tight->config.rel_tolerance = 1e-14;
  tight->config.abs_tolerance = 1e-15;
  tight->config.max_iterations = 50;
  planner->config = tight->config;
  // At knot 0 and at knot 100 (the tail problem from t = 1.0 s with the same footsteps).
  for (int knot : {0, 100}) {
    const auto full = planner_test::ThreeStepWalk();
    ASSERT_EQ(planner->MakePlan(full, Standing(), *plan), Status::kOk);
    auto request = full;
    request.t0_s = 0.01 * knot;
    request.horizon_s = full.horizon_s - request.t0_s;
    const PointMassModel::State xk = plan->x[knot];
    const PointMassModel::State vx = plan->vx[knot];
    const PointMassModel::StateMat vxx = plan->vxx[knot];
    // The tail problem's optimum from the nominal state is the nominal itself.
    EXPECT_NEAR(OptimalCost(request, xk), plan->v0[knot], 1e-9 * plan->v0[knot]);
    const double h = 1e-3;  // [m] or [m/s]
    PointMassModel::State fd_grad;
    PointMassModel::StateMat fd_hess;
    double jp[6], jm[6];
    const double j0 = OptimalCost(request, xk);
    for (int i = 0; i < 6; ++i) {
      PointMassModel::State a = xk, b = xk;
      a(i) += h;
      b(i) -= h;
      jp[i] = OptimalCost(request, a);
      jm[i] = OptimalCost(request, b);
      fd_grad(i) = (jp[i] - jm[i]) / (2 * h);
      fd_hess(i, i) = (jp[i] - 2 * j0 + jm[i]) / (h * h);
    }
    for (int i = 0; i < 6; ++i) {
      for (int j = i + 1; j < 6; ++j) {
        PointMassModel::State a = xk;
        a(i) += h;
        a(j) += h;
        PointMassModel::State b = xk;
        b(i) -= h;
        b(j) -= h;
        // d2J/dxi dxj = (J(+i+j) + J(-i-j) - J(+i) - J(-i) - J(+j) - J(-j) + 2 J0) / (2 h^2)
        fd_hess(i, j) = fd_hess(j, i) = (OptimalCost(request, a) + OptimalCost(request, b) -
                                         jp[i] - jm[i] - jp[j] - jm[j] + 2 * j0) /
                                        (2 * h * h);
      }
    }
    // Measured agreement ~1e-7 relative (FD truncation O(h^2 J'''), rounding ~1e-16 J / h^2).
    EXPECT_LT((vx - fd_grad).norm(), 1e-6 * (1.0 + fd_grad.norm()))
        << "knot " << knot << "\n" << vx.transpose() << "\n" << fd_grad.transpose();
    EXPECT_LT((vxx - fd_hess).norm(), 1e-6 * fd_hess.norm())
        << "knot " << knot << "\n" << vxx << "\n\n" << fd_hess;
  }
}

TEST_F(PointMassDdp, TerrainHeightsMoveTheCoMHeight) {
  const double heights[4] = {0.0, 0.1, 0.25, 0.15};
  ASSERT_EQ(planner->MakePlan(planner_test::ThreeStepWalk(0.6, 3.0, heights), Standing(), *plan),
            Status::kOk);
  auto flat = std::make_unique<PointMassPlanner::Plan>();
  ASSERT_EQ(planner->MakePlan(planner_test::ThreeStepWalk(0.6, 3.0), Standing(), *flat),
            Status::kOk);
  // Flat ground: the CoM stays at 0.88 m (within 5 mm) the whole time.
  double flat_dev = 0.0;
  for (int t = 0; t <= flat->n_knots; ++t) {
    flat_dev = std::max(flat_dev, std::fabs(flat->x[t](2) - 0.88));
  }
  EXPECT_LT(flat_dev, 0.005);
  // Terrain: the mean CoM height over each stance follows the terrain's ups and downs, its
  // maximum falls in the highest stance (0.25 m, CoM 1.13 m), and it settles at 0.15 + 0.88.
  double mean[4] = {0, 0, 0, 0};
  int count[4] = {0, 0, 0, 0};
  int argmax = 0;
  for (int t = 0; t <= plan->n_knots; ++t) {
    const int stance = std::min(3, t / 60);
    mean[stance] += plan->x[t](2);
    ++count[stance];
    if (plan->x[t](2) > plan->x[argmax](2)) argmax = t;
  }
  for (int i = 0; i < 4; ++i) mean[i] /= count[i];
  EXPECT_LT(mean[0], mean[1]);
  EXPECT_LT(mean[1], mean[2]);
  EXPECT_GT(mean[2], mean[3]);
  for (int i = 0; i < 4; ++i) {
    // Preview shifts the height towards the neighbours' heights: within 5 cm of its own.
    EXPECT_NEAR(mean[i], heights[i] + 0.88, 0.05) << "stance " << i;
  }
  EXPECT_GE(argmax, 120);
  EXPECT_LT(argmax, 180);
  EXPECT_NEAR(plan->x[argmax](2), 1.13, 0.05);
  EXPECT_NEAR(plan->x[plan->n_knots](2), 1.03, 0.005);
}

TEST_F(PointMassDdp, LqrInitialisationSeedsTerminalValueAndFirstRollout) {
  planner->config.max_iterations = 1;
  DdpReport rep;
  (void)planner->MakePlan(planner_test::ThreeStepWalk(), Standing(), *plan, &rep);
  // V_xx at the end is the LQR matrix; knot N holds the LQR gain.
  EXPECT_EQ(plan->vxx[plan->n_knots], planner->ddp().terminal_p());
  EXPECT_EQ(plan->k[plan->n_knots], planner->ddp().terminal_k());
  // cost_history[0] is the cost of rolling out u = u* - K_lqr (X - X*) from X0.
  const auto& m = planner->model;
  PointMassModel::State x = Standing();
  double j = 0.0;
  for (int t = 0; t < plan->n_knots; ++t) {
    const PointMassModel::Control u =
        plan->u_des[t] - planner->ddp().terminal_k() * (x - plan->x_des[t]);
    j += planner->cost.Stage(x, plan->x_des[t], u, plan->u_des[t]);
    x = m.Step(x, u);
  }
  const PointMassModel::State dn = x - plan->x_des[plan->n_knots];
  j += 0.5 * dn.dot(planner->ddp().terminal_p() * dn);
  EXPECT_NEAR(rep.cost_history[0], j, 1e-12 * j);
}

TEST_F(PointMassDdp, RejectsBadInputsAndMarksThePlanInvalid) {
  ASSERT_EQ(planner->MakePlan(planner_test::ThreeStepWalk(), Standing(), *plan), Status::kOk);
  PointMassModel::State bad = Standing();
  bad(3) = NAN;
  DdpReport rep;
  EXPECT_EQ(planner->MakePlan(planner_test::ThreeStepWalk(), bad, *plan, &rep),
            Status::kInvalidInput);
  EXPECT_EQ(rep.status, Status::kInvalidInput);
  EXPECT_FALSE(plan->valid);
  fw::planner::PlanSample<PointMassModel> s;
  EXPECT_EQ(plan->Sample(0.1, s), Status::kNotReady);
  // Below the admissible height (1/z singularity).
  PointMassModel::State low = Standing();
  low(2) = 0.05;
  EXPECT_EQ(planner->MakePlan(planner_test::ThreeStepWalk(), low, *plan), Status::kInvalidInput);
  // More knots than the buffer holds.
  EXPECT_EQ(planner->MakePlan(planner_test::ThreeStepWalk(0.6, 6.0), Standing(), *plan),
            Status::kCapacityExceeded);
  // Request dt different from the model's.
  auto r = planner_test::ThreeStepWalk();
  r.dt_s = 0.005;
  r.horizon_s = 1.0;
  EXPECT_EQ(planner->MakePlan(r, Standing(), *plan), Status::kInvalidInput);
  // Footsteps out of order.
  r = planner_test::ThreeStepWalk();
  r.footsteps[2].touchdown_s = 0.1;
  EXPECT_EQ(planner->MakePlan(r, Standing(), *plan), Status::kInvalidInput);
  EXPECT_FALSE(plan->valid);
}

TEST_F(PointMassDdp, SolveIsDeterministicAndAllocationFree) {
  auto other = std::make_unique<PointMassPlanner::Plan>();
  const auto request = planner_test::ThreeStepWalk();
  test_support::AllocationCounter counter;
  ASSERT_EQ(planner->MakePlan(request, Standing(), *plan), Status::kOk);
  ASSERT_EQ(planner->MakePlan(request, Standing(), *other), Status::kOk);
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_EQ(std::memcmp(plan->x.data(), other->x.data(), sizeof(plan->x)), 0);
  EXPECT_EQ(std::memcmp(plan->vxx.data(), other->vxx.data(), sizeof(plan->vxx)), 0);
  EXPECT_EQ(std::memcmp(plan->k.data(), other->k.data(), sizeof(plan->k)), 0);
}

TEST(PointMassValueProducts, StructuredProductsEqualDenseOnes) {
  PointMassModel m;
  PointMassModel::State x;
  x << 0.1, -0.2, 0.95, 0.3, 0.1, -0.2;
  PointMassModel::Control u(0.05, -0.1, 1700.0);
  PointMassModel::StateMat fx;
  PointMassModel::InputMat fu;
  m.Linearize(x, u, fx, fu);
  PointMassModel::StateMat v = PointMassModel::StateMat::Random();
  v = (v * v.transpose()).eval();
  PointMassModel::StateMat a;
  PointMassModel::GainMat b;
  PointMassModel::ControlMat c;
  m.ValueProducts(fx, fu, v, a, b, c);
  EXPECT_LT((a - fx.transpose() * v * fx).norm(), 1e-13 * v.norm());
  EXPECT_LT((b - fu.transpose() * v * fx).norm(), 1e-13 * v.norm());
  EXPECT_LT((c - fu.transpose() * v * fu).norm(), 1e-13 * v.norm());
}

}  // namespace
