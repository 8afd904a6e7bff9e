// delay_predictor_test.cc: the fixed-delay predictor (thesis 6.2.4) on the model alone: its
// configuration checks, the ring's order (oldest command first), the visible fallbacks (not
// ready, non-finite state), T = 0 as a copy, one predicted tick against the forward dynamics
// done by hand, and zero allocations.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "firmware/estimation/delay_predictor.h"
#include "firmware/model/configuration.h"
#include "tests/support/alloc_counter.h"

namespace fw::estimation {
namespace {

constexpr int kNq = RobotModel::kNq;
constexpr int kNv = RobotModel::kNv;
constexpr int kNj = RobotModel::kNumJoints;

DelayPredictorConfig Config(int ticks) {
  DelayPredictorConfig c;
  EXPECT_EQ(MakeDefaultDelayPredictorConfig(&c), Status::kOk);
  c.delay_ticks = ticks;
  return c;
}

// Standing-like state: pelvis 0.9 m up, joints at zero, a small velocity.
void State(Vec<kNq>* q, Vec<kNv>* v) {
  *q = model::NeutralConfiguration<RobotModel>();
  (*q)(2) = 0.9;
  *v = Vec<kNv>::Zero();
  for (int i = 0; i < kNv; ++i) (*v)(i) = 0.01 * std::sin(1.0 + i);
}

hal::CommandFrame Command(double tau_Nm, double kd) {
  hal::CommandFrame f;
  f.motors_enabled = true;
  f.num_joints = kNj;
  for (int j = 0; j < kNj; ++j) {
    f.joints[static_cast<std::size_t>(j)].tau_ff_Nm = tau_Nm;
    f.joints[static_cast<std::size_t>(j)].kd_Nms_per_rad = kd;
  }
  return f;
}

TEST(DelayPredictor, ConfigurationIsChecked) {
  auto p = std::make_unique<DelayPredictor>();
  EXPECT_EQ(p->Configure(Config(9)), Status::kInvalidInput);
  EXPECT_EQ(p->Configure(Config(-1)), Status::kInvalidInput);
  DelayPredictorConfig c = Config(2);
  c.dt_s = 0.0;
  EXPECT_EQ(p->Configure(c), Status::kInvalidInput);
  c = Config(2);
  c.sole_frames[1] = RobotModel::kNumFrames;
  EXPECT_EQ(p->Configure(c), Status::kInvalidInput);
  EXPECT_EQ(p->Configure(Config(kMaxDelayTicks)), Status::kOk);
}

TEST(DelayPredictor, FallsBackVisiblyUntilTCommandsAndOnANonFiniteState) {
  auto p = std::make_unique<DelayPredictor>();
  ASSERT_EQ(p->Configure(Config(3)), Status::kOk);
  EstimatorOutput est;
  State(&est.q, &est.v);
  est.contact = ContactState::kDouble;
  auto out = std::make_unique<EstimatorOutput>();
  p->Record(Command(0.0, 1.0));
  p->Record(Command(0.0, 1.0));
  EXPECT_EQ(p->Predict(est, out.get()), Status::kNotReady);
  EXPECT_EQ(out->q, est.q) << "the uncompensated estimate";
  EXPECT_EQ(p->stats().fallbacks, 1u);
  EXPECT_EQ(p->stats().not_ready, 1u);
  p->Record(Command(0.0, 1.0));
  EXPECT_EQ(p->Predict(est, out.get()), Status::kOk);
  EXPECT_NE(out->q, est.q);
  EXPECT_EQ(p->stats().predictions, 1u);
  est.v(7) = NAN;
  EXPECT_EQ(p->Predict(est, out.get()), Status::kInvalidInput);
  EXPECT_TRUE(std::isnan(out->v(7))) << "a copy of the input, which the estimator flags itself";
  EXPECT_EQ(p->stats().fallbacks, 2u);
}

TEST(DelayPredictor, ZeroTicksIsACopy) {
  auto p = std::make_unique<DelayPredictor>();
  ASSERT_EQ(p->Configure(Config(0)), Status::kOk);
  EstimatorOutput est;
  State(&est.q, &est.v);
  auto out = std::make_unique<EstimatorOutput>();
  EXPECT_EQ(p->Predict(est, out.get()), Status::kOk);
  EXPECT_EQ(out->q, est.q);
  EXPECT_EQ(out->v, est.v);
}

// One tick in double support, explicit law, against Eq. 6.7's KKT equivalent written out here:
// the contacts' rows held, the joint torques the command's, semi-implicit Euler.
TEST(DelayPredictor, OneTickMatchesTheConstrainedDynamicsAndUsesTheOldestCommandFirst) {
  auto p = std::make_unique<DelayPredictor>();
  DelayPredictorConfig c = Config(2);
  c.implicit_law = false;
  ASSERT_EQ(p->Configure(c), Status::kOk);
  Vec<kNq> q;
  Vec<kNv> v;
  State(&q, &v);
  // Ticks: +20 N m on every joint, then -20 N m: the prediction must apply +20 first.
  p->Record(Command(20.0, 0.0));
  p->Record(Command(-20.0, 0.0));
  Vec<kNq> q2;
  Vec<kNv> v2;
  ASSERT_EQ(p->PredictState(q, v, ContactState::kDouble, &q2, &v2), Status::kOk);
  auto dyn = std::make_unique<RobotDynamics>();
  auto fd = std::make_unique<DelayPredictor::ForwardDynamics>();
  DelayPredictor::ForwardDynamics::Contacts contacts;
  contacts.frame = c.sole_frames;
  contacts.active = {{true, true}};
  Vec<kNq> qk = q;
  Vec<kNv> vk = v;
  for (double tau : {20.0, -20.0}) {
    ASSERT_EQ(dyn->Update(qk, vk), Status::kOk);
    Vec<kNv> qdd;
    DelayPredictor::ForwardDynamics::WrenchVector lambda;
    ASSERT_EQ(fd->Solve(*dyn, contacts, Vec<kNj>::Constant(tau), Vec<kNj>::Zero(), &qdd, &lambda), Status::kOk);
    vk += c.dt_s * qdd;
    Vec<kNq> next;
    ASSERT_EQ(model::Integrate<RobotModel>(qk, vk, c.dt_s, &next), Status::kOk);
    qk = next;
  }
  EXPECT_LT((v2 - vk).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((q2 - qk).cwiseAbs().maxCoeff(), 1e-12);
  // The other order gives a different state (the test sees the order).
  ASSERT_EQ(p->Configure(c), Status::kOk);
  p->Record(Command(-20.0, 0.0));
  p->Record(Command(20.0, 0.0));
  Vec<kNq> q3;
  Vec<kNv> v3;
  ASSERT_EQ(p->PredictState(q, v, ContactState::kDouble, &q3, &v3), Status::kOk);
  EXPECT_GT((q3 - q2).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(DelayPredictor, PredictsWithoutAllocating) {
  static DelayPredictor p;
  ASSERT_EQ(p.Configure(Config(kMaxDelayTicks)), Status::kOk);
  static EstimatorOutput est, out;
  State(&est.q, &est.v);
  test_support::AllocationCounter counter;
  for (int it = 0; it < 100; ++it) {
    p.Record(Command(std::sin(it), 5.0));
    est.contact = static_cast<ContactState>(it % 4);
    IgnoreStatus(p.Predict(est, &out), "counted below");
  }
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_EQ(p.stats().predictions, 100u - (kMaxDelayTicks - 1));
}

}  // namespace
}  // namespace fw::estimation
