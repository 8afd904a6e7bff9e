// contact_forward_dynamics_test.cc: the QR-based contact-consistent forward dynamics (thesis
// Eq. 6.5-6.7) against a direct KKT solve of [M -J^T; J 0] [qdd; lambda] = [S tau - h; -Jdot v]
// (the independent oracle), the constraint J qdd + Jdot v = 0, the residual of the equations of
// motion, the sole acceleration by finite differences of the sole velocity along the motion,
// bad inputs and zero allocations.
#include <array>
#include <cstdio>
#include <memory>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "firmware/model/contact_forward_dynamics.h"
#include "tests/firmware/model/test_robots.h"
#include "tests/support/alloc_counter.h"

namespace model_test {
namespace {

using Model = fw::robot::test_atlas_v5::Model;
using Dyn = fw::model::Dynamics<Model>;
using Fd = fw::model::ContactForwardDynamics<Model>;
constexpr int kNv = Model::kNv;
constexpr int kNj = Model::kNumJoints;
constexpr int kSamples = 40;

Fd::Contacts SoleContacts(bool left, bool right) {
  Fd::Contacts c;
  c.frame = {{Model::kSoles[0].frame, Model::kSoles[1].frame}};
  c.active = {{left, right}};
  return c;
}

struct Fixture {
  std::unique_ptr<Dyn> dyn = std::make_unique<Dyn>();
  std::unique_ptr<Fd> fd = std::make_unique<Fd>();
};

// The oracle: the full KKT system with the same J and Jdot v rows (from Dynamics, not from Fd).
void KktSolve(const Dyn& dyn, const Fd::Contacts& contacts, const Fd::JointVector& tau, const Fd::JointVector& added,
              Eigen::VectorXd* qdd, Eigen::VectorXd* lambda) {
  std::vector<int> frames;
  for (int c = 0; c < 2; ++c) {
    if (contacts.active[static_cast<std::size_t>(c)]) frames.push_back(contacts.frame[static_cast<std::size_t>(c)]);
  }
  const int k = 6 * static_cast<int>(frames.size());
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(kNv + k, kNv + k);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(kNv + k);
  kkt.topLeftCorner(kNv, kNv) = dyn.M();
  kkt.topLeftCorner(kNv, kNv).diagonal().tail(kNj) += added;
  rhs.head(kNv) = -dyn.h();
  rhs.segment(6, kNj) += tau;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    Dyn::Jacobian j;
    fw::Vec6 jdv;
    EXPECT_EQ(dyn.FrameJacobian(frames[i], &j), fw::Status::kOk);
    EXPECT_EQ(dyn.FrameJdotV(frames[i], &jdv), fw::Status::kOk);
    const int r = kNv + 6 * static_cast<int>(i);
    kkt.block(r, 0, 6, kNv) = j;
    kkt.block(0, r, kNv, 6) = -j.transpose();
    rhs.segment(r, 6) = -jdv;
  }
  const Eigen::VectorXd x = kkt.fullPivLu().solve(rhs);
  *qdd = x.head(kNv);
  *lambda = x.tail(k);
}

TEST(ContactForwardDynamics, AgreesWithADirectKktSolveAndSatisfiesTheConstraintAndTheEquationsOfMotion) {
  Fixture f;
  RandomStates<Model> rnd(21);
  const std::array<std::array<bool, 2>, 4> sets = {{{false, false}, {true, false}, {false, true}, {true, true}}};
  double worst_qdd = 0.0, worst_lambda = 0.0, worst_constraint = 0.0, worst_residual = 0.0;
  for (int s = 0; s < kSamples; ++s) {
    ASSERT_EQ(f.dyn->Update(rnd.Configuration(), rnd.Velocity()), fw::Status::kOk);
    const Fd::JointVector tau = 50.0 * rnd.Vector(1.0).tail<kNj>();
    // Half of the samples with an added joint inertia (the implicit impedance law's term).
    const Fd::JointVector added = (s % 2 == 0) ? Fd::JointVector::Zero() : Fd::JointVector(0.05 * (rnd.Vector(1.0).tail<kNj>().array() + 1.0));
    for (const auto& set : sets) {
      const Fd::Contacts contacts = SoleContacts(set[0], set[1]);
      Fd::TangentVector qdd;
      Fd::WrenchVector lambda;
      ASSERT_EQ(f.fd->Solve(*f.dyn, contacts, tau, added, &qdd, &lambda), fw::Status::kOk);
      Eigen::VectorXd qdd_kkt, lambda_kkt;
      KktSolve(*f.dyn, contacts, tau, added, &qdd_kkt, &lambda_kkt);
      worst_qdd = std::fmax(worst_qdd, RelativeError(qdd, qdd_kkt));
      // lambda in contact order (inactive zero) vs the KKT's stacked active rows.
      Eigen::VectorXd lambda_active(lambda_kkt.size());
      int r = 0;
      for (int c = 0; c < 2; ++c) {
        if (set[static_cast<std::size_t>(c)]) {
          lambda_active.segment(r, 6) = lambda.segment<6>(6 * c);
          r += 6;
        } else {
          EXPECT_EQ(lambda.segment<6>(6 * c).norm(), 0.0) << "an inactive contact carries no wrench";
        }
      }
      if (r > 0) worst_lambda = std::fmax(worst_lambda, RelativeError(lambda_active, lambda_kkt));
      // J qdd + Jdot v = 0 on the active contacts (m/s^2, rad/s^2).
      if (r > 0) {
        const int rows = f.fd->num_rows();
        EXPECT_EQ(rows, r);
        const Eigen::VectorXd acc = f.fd->jacobian().topRows(rows) * qdd + f.fd->jdot_v().head(rows);
        worst_constraint = std::fmax(worst_constraint, acc.cwiseAbs().maxCoeff());
      }
      // (M + D) qdd + h - S tau - J^T lambda = 0 (N, N m), relative to |h| + |S tau|.
      Fd::TangentVector res = f.dyn->M() * qdd + f.dyn->h();
      res.tail<kNj>() += added.cwiseProduct(qdd.tail<kNj>()) - tau;
      for (int c = 0; c < 2; ++c) {
        Dyn::Jacobian j;
        ASSERT_EQ(f.dyn->FrameJacobian(contacts.frame[static_cast<std::size_t>(c)], &j), fw::Status::kOk);
        res -= j.transpose() * lambda.segment<6>(6 * c);
      }
      const double scale = f.dyn->h().cwiseAbs().maxCoeff() + tau.cwiseAbs().maxCoeff();
      worst_residual = std::fmax(worst_residual, res.cwiseAbs().maxCoeff() / scale);
    }
  }
  std::printf("worst of %d states x 4 contact sets: qdd vs KKT %.1e, lambda vs KKT %.1e (relative), |J qdd + Jdot v| "
              "%.1e m/s^2, EoM residual %.1e (relative)\n",
              kSamples, worst_qdd, worst_lambda, worst_constraint, worst_residual);
  EXPECT_LT(worst_qdd, 1e-9) << "qdd vs KKT, relative";
  EXPECT_LT(worst_lambda, 1e-9) << "lambda vs KKT, relative";
  EXPECT_LT(worst_constraint, 1e-8) << "|J qdd + Jdot v|, m/s^2";
  EXPECT_LT(worst_residual, 1e-11) << "equations of motion residual, relative";
}

// The contact acceleration by central finite differences of the sole's velocity J(q) v along
// the motion (q(t), v(t) = v + t qdd, q(t) by the midpoint velocity): zero on a held sole,
// nonzero on the free one (the test can tell them apart).
TEST(ContactForwardDynamics, HeldSoleAccelerationIsZeroByFiniteDifferences) {
  Fixture f;
  Dyn plus, minus;
  RandomStates<Model> rnd(33);
  constexpr double kStep = 1e-5;  // s: truncation ~1e-10, rounding ~1e-11 of the velocities
  double worst_held = 0.0, smallest_free = 1e9;
  for (int s = 0; s < 10; ++s) {
    const auto q = rnd.Configuration();
    const auto v = rnd.Velocity();
    ASSERT_EQ(f.dyn->Update(q, v), fw::Status::kOk);
    const Fd::JointVector tau = 50.0 * rnd.Vector(1.0).tail<kNj>();
    Fd::TangentVector qdd;
    Fd::WrenchVector lambda;
    ASSERT_EQ(f.fd->Solve(*f.dyn, SoleContacts(true, false), tau, Fd::JointVector::Zero(), &qdd, &lambda),
              fw::Status::kOk);
    Dyn::ConfigVector qp, qm;
    ASSERT_EQ(fw::model::Integrate<Model>(q, v + 0.5 * kStep * qdd, kStep, &qp), fw::Status::kOk);
    ASSERT_EQ(fw::model::Integrate<Model>(q, v - 0.5 * kStep * qdd, -kStep, &qm), fw::Status::kOk);
    ASSERT_EQ(plus.Update(qp, v + kStep * qdd), fw::Status::kOk);
    ASSERT_EQ(minus.Update(qm, v - kStep * qdd), fw::Status::kOk);
    for (int c = 0; c < 2; ++c) {
      fw::Vec6 vp, vm;
      ASSERT_EQ(plus.FrameVelocity(Model::kSoles[static_cast<std::size_t>(c)].frame, &vp), fw::Status::kOk);
      ASSERT_EQ(minus.FrameVelocity(Model::kSoles[static_cast<std::size_t>(c)].frame, &vm), fw::Status::kOk);
      const double acc = ((vp - vm) / (2.0 * kStep)).cwiseAbs().maxCoeff();
      if (c == 0) worst_held = std::fmax(worst_held, acc);
      if (c == 1) smallest_free = std::fmin(smallest_free, acc);
    }
  }
  std::printf("held sole acceleration by finite differences: worst %.1e m/s^2; free sole: smallest %.2f m/s^2\n",
              worst_held, smallest_free);
  EXPECT_LT(worst_held, 1e-4) << "held sole acceleration by finite differences, m/s^2";
  EXPECT_GT(smallest_free, 1e-2) << "the free sole accelerates";
}

TEST(ContactForwardDynamics, BadInputsGiveAStatusAndZeroOutput) {
  Fixture f;
  RandomStates<Model> rnd(5);
  ASSERT_EQ(f.dyn->Update(rnd.Configuration(), rnd.Velocity()), fw::Status::kOk);
  Fd::TangentVector qdd = Fd::TangentVector::Ones();
  Fd::WrenchVector lambda = Fd::WrenchVector::Ones();
  Fd::JointVector tau = Fd::JointVector::Zero();
  tau[3] = NAN;
  EXPECT_EQ(f.fd->Solve(*f.dyn, SoleContacts(true, true), tau, Fd::JointVector::Zero(), &qdd, &lambda),
            fw::Status::kInvalidInput);
  EXPECT_EQ(qdd.norm() + lambda.norm(), 0.0);
  tau[3] = 0.0;
  Fd::JointVector added = Fd::JointVector::Zero();
  added[0] = -1.0;
  EXPECT_EQ(f.fd->Solve(*f.dyn, SoleContacts(true, true), tau, added, &qdd, &lambda), fw::Status::kInvalidInput);
  Fd::Contacts same = SoleContacts(true, true);
  same.frame[1] = same.frame[0];  // the same sole twice: J is rank 6, not 12
  qdd.setOnes();
  EXPECT_EQ(f.fd->Solve(*f.dyn, same, tau, Fd::JointVector::Zero(), &qdd, &lambda), fw::Status::kNumericalFailure);
  EXPECT_EQ(qdd.norm() + lambda.norm(), 0.0);
  Fd::Contacts bad = SoleContacts(true, false);
  bad.frame[0] = Model::kNumFrames;
  EXPECT_EQ(f.fd->Solve(*f.dyn, bad, tau, Fd::JointVector::Zero(), &qdd, &lambda), fw::Status::kOutOfRange);
}

TEST(ContactForwardDynamics, SolvesWithoutAllocating) {
  static Dyn dyn;
  static Fd fd;
  RandomStates<Model> rnd(8);
  const auto q = rnd.Configuration();
  const auto v = rnd.Velocity();
  const Fd::JointVector tau = 10.0 * rnd.Vector(1.0).tail<kNj>();
  Fd::TangentVector qdd;
  Fd::WrenchVector lambda;
  double checksum = 0.0;
  test_support::AllocationCounter counter;
  for (int it = 0; it < 300; ++it) {
    ASSERT_EQ(dyn.Update(q, v), fw::Status::kOk);
    ASSERT_EQ(fd.Solve(dyn, SoleContacts(it % 3 != 1, it % 3 != 2), tau, Fd::JointVector::Zero(), &qdd, &lambda),
              fw::Status::kOk);
    checksum += qdd(0);
  }
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_TRUE(std::isfinite(checksum));
}

}  // namespace
}  // namespace model_test
