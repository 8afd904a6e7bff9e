// model_error_force_test.cc: the Eq. 6.4 estimator against the model's RNEA as oracle (r = -RNEA(q,
// v, qdd) + S' tau + J' lambda), its filter, bounds, health check, bad inputs and allocations.
#include "firmware/estimation/model_error_force.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "tests/support/alloc_counter.h"

namespace fw::estimation {
namespace {

constexpr int kNv = RobotModel::kNv;
constexpr int kJ = RobotModel::kNumJoints;
constexpr hal::TimeNs kDtNs = 1000000;

struct Case {
  Vec<RobotModel::kNq> q;
  Vec<kNv> v, a;
  Vec<kJ> tau;
  std::array<Vec6, 2> wrench_sole{};  // [f; m] in sole axes about the sole origin
};

Case RandomCase(std::mt19937* rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Case c;
  c.q = model::NeutralConfiguration<RobotModel>();
  c.q.head<3>() = Vec3(u(*rng), u(*rng), 0.9);
  Quat quat(Vec4(1.0, 0.1 * u(*rng), 0.1 * u(*rng), 0.3 * u(*rng)));
  quat.normalize();
  c.q.segment<4>(3) = Vec4(quat.w(), quat.x(), quat.y(), quat.z());
  for (int j = 0; j < kJ; ++j) c.q[7 + j] = 0.3 * u(*rng);
  for (int i = 0; i < kNv; ++i) {
    c.v[i] = 0.5 * u(*rng);
    c.a[i] = scale * u(*rng);
  }
  for (int j = 0; j < kJ; ++j) c.tau[j] = 50.0 * u(*rng);
  for (auto& w : c.wrench_sole) {
    for (int i = 0; i < 6; ++i) w[i] = (i == 2 ? 800.0 : 30.0) * (i == 2 ? 1.0 + 0.2 * u(*rng) : u(*rng));
  }
  return c;
}

class ModelErrorForceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(MakeDefaultModelErrorForceConfig(&config), Status::kOk);
    config.bound.setConstant(1e6);  // no clipping unless a test sets bounds
    config.reject_factor = 10.0;
    config.min_healthy_ticks = 5;
    config.max_rejected_ticks = 3;
    est->health.valid = true;
    est->health.flags = 0;
    for (auto& w : sensors->foot_wrench) {
      w.freshness.valid = true;
      w.freshness.stale = false;
    }
  }
  // Feeds tick k of a case: v_k = v + (k - 1) a dt, so the backward difference is a.
  Status Feed(ModelErrorForceEstimator* e, const Case& c, int k) {
    est->t_ns = k * kDtNs;
    est->q = c.q;
    est->v = c.v + (k - 1) * 1e-3 * c.a;
    est->joint_tau_Nm = c.tau;
    for (std::size_t f = 0; f < 2; ++f) {
      for (std::size_t i = 0; i < 3; ++i) {
        sensors->foot_wrench[f].force_N[i] = c.wrench_sole[f][static_cast<int>(i)];
        sensors->foot_wrench[f].torque_Nm[i] = c.wrench_sole[f][3 + static_cast<int>(i)];
      }
    }
    EXPECT_EQ(dyn->Update(est->q, est->v), Status::kOk);
    return e->Update(*dyn, *est, *sensors);
  }
  // The oracle: r = -RNEA(q, v, qdd) + S' tau + sum J' [R f; R m], at tick k's velocity.
  Vec<kNv> Expected(const Case& c, int k) {
    const Vec<kNv> v = c.v + (k - 1) * 1e-3 * c.a;
    Vec<kNv> rnea;
    EXPECT_EQ(oracle->InverseDynamics(c.q, v, c.a, &rnea), Status::kOk);
    EXPECT_EQ(oracle->Update(c.q, v), Status::kOk);
    Vec<kNv> r = -rnea;
    r.tail<kJ>() += c.tau;
    for (std::size_t f = 0; f < 2; ++f) {
      Mat3 rot;
      Vec3 p;
      Mat<6, kNv> jac;
      EXPECT_EQ(oracle->FramePlacement(config.sole_frames[f], &rot, &p), Status::kOk);
      EXPECT_EQ(oracle->FrameJacobian(config.sole_frames[f], &jac), Status::kOk);
      Vec6 lambda;
      lambda << rot * c.wrench_sole[f].head<3>(), rot * c.wrench_sole[f].tail<3>();
      r += jac.transpose() * lambda;
    }
    return r;
  }

  ModelErrorForceConfig config;
  std::unique_ptr<RobotDynamics> dyn = std::make_unique<RobotDynamics>();
  std::unique_ptr<RobotDynamics> oracle = std::make_unique<RobotDynamics>();
  std::unique_ptr<EstimatorOutput> est = std::make_unique<EstimatorOutput>();
  std::unique_ptr<hal::SensorFrame> sensors = std::make_unique<hal::SensorFrame>();
};

TEST_F(ModelErrorForceTest, ResidualMatchesRneaOracleAndFilterIsEq64) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    ModelErrorForceEstimator e;
    ASSERT_EQ(e.Configure(config), Status::kOk);
    const Case c = RandomCase(&rng, 2.0);
    EXPECT_EQ(Feed(&e, c, 1), Status::kNotReady);  // no finite difference yet
    EXPECT_TRUE(e.tau_err().isZero());
    ASSERT_EQ(Feed(&e, c, 2), Status::kOk);
    const Vec<kNv> r = Expected(c, 2);
    // qdd from the difference of v's 1e-3 steps: relative error ~1e-13 of |v| / dt.
    EXPECT_LT((e.qdd() - c.a).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((e.residual() - r).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + r.cwiseAbs().maxCoeff())) << "trial " << trial;
    EXPECT_LT((e.tau_err() - 0.01 * r).cwiseAbs().maxCoeff(), 1e-8 * (1.0 + r.cwiseAbs().maxCoeff()));
  }
}

TEST_F(ModelErrorForceTest, ConvergesToAConstantResidualAndTurnsHealthy) {
  std::mt19937 rng(3);
  Case c = RandomCase(&rng, 0.0);  // a = 0: a steady residual
  ModelErrorForceEstimator e;
  ASSERT_EQ(e.Configure(config), Status::kOk);
  ASSERT_EQ(Feed(&e, c, 1), Status::kNotReady);
  EXPECT_FALSE(e.healthy());
  for (int k = 2; k < 1500; ++k) ASSERT_EQ(Feed(&e, c, k), Status::kOk);
  EXPECT_TRUE(e.healthy());
  const Vec<kNv> r = Expected(c, 2);
  // 0.99^1498 = 2.9e-7 of the residual left.
  EXPECT_LT((e.tau_err() - r).cwiseAbs().maxCoeff(), 1e-6 * r.cwiseAbs().maxCoeff());
}

TEST_F(ModelErrorForceTest, BoundsClipAndImplausibleResidualsAreRejectedThenUnhealthy) {
  std::mt19937 rng(5);
  Case c = RandomCase(&rng, 0.0);
  config.bound.setConstant(5.0);
  config.reject_factor = 1e6;  // first only the clipping
  ModelErrorForceEstimator e;
  ASSERT_EQ(e.Configure(config), Status::kOk);
  for (int k = 1; k < 600; ++k) IgnoreStatus(Feed(&e, c, k), "checked below");
  EXPECT_LE(e.tau_err().cwiseAbs().maxCoeff(), 5.0);
  EXPECT_GT(e.stats().clamped_ticks, 0u);
  EXPECT_TRUE(e.healthy());

  // Now an implausible wrench (a fault): rejected, the estimate held, unhealthy after 3 in a row.
  // A calm case: joint torques such that every joint's residual is 20 N m (bound 100 N m); the
  // base rows get a large bound (a random wrench pair does not balance the robot's weight).
  config.reject_factor = 3.0;
  config.bound.setConstant(100.0);
  config.bound.head<6>().setConstant(1e6);
  ASSERT_EQ(e.Configure(config), Status::kOk);
  Case calm = c;
  calm.tau -= Expected(c, 2).tail<kJ>() - Vec<kJ>::Constant(20.0);
  for (int k = 1; k < 1500; ++k) ASSERT_NE(Feed(&e, calm, k), Status::kOutOfRange);
  const Vec<kNv> held = e.tau_err();
  ASSERT_TRUE(e.healthy());
  Case bad = calm;
  bad.wrench_sole[0][2] = 1e5;  // 100 kN on the left sole
  for (int k = 1500; k < 1504; ++k) EXPECT_EQ(Feed(&e, bad, k), Status::kOutOfRange);
  EXPECT_FALSE(e.healthy());
  EXPECT_EQ(e.tau_err(), held);
  EXPECT_EQ(e.stats().rejected_ticks, 4u);
  EXPECT_EQ(e.stats().unhealthy_entries, 1u);
  // Healthy again after min_healthy_ticks plausible ticks.
  for (int k = 1504; k < 1504 + 5; ++k) EXPECT_EQ(Feed(&e, calm, k), Status::kOk);
  EXPECT_TRUE(e.healthy());
}

TEST_F(ModelErrorForceTest, InvalidOrNonFiniteInputsSkipTheUpdate) {
  std::mt19937 rng(9);
  Case c = RandomCase(&rng, 0.0);
  ModelErrorForceEstimator e;
  ASSERT_EQ(e.Configure(config), Status::kOk);
  for (int k = 1; k < 50; ++k) IgnoreStatus(Feed(&e, c, k), "warm-up");
  const Vec<kNv> before = e.tau_err();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Case bad = c;
  bad.wrench_sole[1][4] = nan;
  EXPECT_EQ(Feed(&e, bad, 50), Status::kInvalidInput);
  bad = c;
  bad.tau[3] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(Feed(&e, bad, 51), Status::kInvalidInput);
  sensors->foot_wrench[0].freshness.stale = true;
  EXPECT_EQ(Feed(&e, c, 52), Status::kInvalidInput);
  sensors->foot_wrench[0].freshness.stale = false;
  est->health.valid = false;
  EXPECT_EQ(Feed(&e, c, 53), Status::kInvalidInput);
  est->health.valid = true;
  EXPECT_EQ(e.tau_err(), before);
  EXPECT_TRUE(e.tau_err().allFinite());
  EXPECT_EQ(e.stats().skipped_ticks, 4u);
  // The finite difference restarts after a skip, and a time step far off the tick is no step.
  EXPECT_EQ(Feed(&e, c, 54), Status::kNotReady);
  EXPECT_EQ(Feed(&e, c, 60), Status::kNotReady);
  EXPECT_EQ(Feed(&e, c, 61), Status::kOk);
}

TEST_F(ModelErrorForceTest, RejectsBadConfigurations) {
  ModelErrorForceEstimator e;
  for (double alpha : {-0.1, 1.0, std::numeric_limits<double>::quiet_NaN()}) {
    ModelErrorForceConfig c = config;
    c.alpha = alpha;
    EXPECT_EQ(e.Configure(c), Status::kInvalidInput) << alpha;
  }
  ModelErrorForceConfig c = config;
  c.bound[3] = -1.0;
  EXPECT_EQ(e.Configure(c), Status::kInvalidInput);
  c = config;
  c.sole_frames[1] = RobotModel::kNumFrames;
  EXPECT_EQ(e.Configure(c), Status::kInvalidInput);
  c = config;
  c.reject_factor = 0.5;
  EXPECT_EQ(e.Configure(c), Status::kInvalidInput);
  EXPECT_EQ(e.Update(*dyn, *est, *sensors), Status::kNotReady);  // unconfigured after the failures
}

TEST_F(ModelErrorForceTest, DefaultBoundsAndZeroAllocations) {
  ModelErrorForceConfig d;
  ASSERT_EQ(MakeDefaultModelErrorForceConfig(&d), Status::kOk);
  EXPECT_EQ(d.alpha, 0.99);
  EXPECT_EQ(d.bound[2], 150.0);
  EXPECT_EQ(d.bound[5], 100.0);
  for (int j = 0; j < kJ; ++j) {
    EXPECT_GT(d.bound[6 + j], 0.0);
    EXPECT_LE(d.bound[6 + j], 50.0);
  }
  std::mt19937 rng(11);
  const Case c = RandomCase(&rng, 1.0);
  ModelErrorForceEstimator e;
  ASSERT_EQ(e.Configure(d), Status::kOk);
  test_support::AllocationCounter counter;
  for (int k = 1; k < 2000; ++k) IgnoreStatus(Feed(&e, c, k), "allocations only");
  EXPECT_EQ(counter.allocations(), 0);
}

}  // namespace
}  // namespace fw::estimation
