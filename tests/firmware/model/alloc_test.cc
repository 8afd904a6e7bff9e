// alloc_test.cc: 10,000 evaluations of every dynamics entry point allocate nothing.
#include <array>
#include <memory>

#include <gtest/gtest.h>

#include "firmware/model/dynamics.h"
#include "firmware/model/robot.h"
#include "tests/firmware/model/test_robots.h"
#include "tests/support/alloc_counter.h"

namespace model_test {
namespace {

template <class Model>
void RunWithoutAllocating() {
  using Dyn = fw::model::Dynamics<Model>;
  static Dyn dyn;  // statically allocated workspace, as on the robot
  constexpr int kStates = 16;
  std::array<typename Dyn::ConfigVector, kStates> qs;
  std::array<typename Dyn::TangentVector, kStates> vs, as;
  RandomStates<Model> rnd(5);
  for (int i = 0; i < kStates; ++i) {
    qs[static_cast<std::size_t>(i)] = rnd.Configuration();
    vs[static_cast<std::size_t>(i)] = rnd.Velocity();
    as[static_cast<std::size_t>(i)] = rnd.Acceleration();
  }
  static typename Dyn::Jacobian jac;
  static typename Dyn::ComJacobian jcom;
  typename Dyn::TangentVector tau;
  typename Dyn::ConfigVector q_next;
  fw::Vec6 jdot_v;
  double checksum = 0.0;
  test_support::AllocationCounter counter;
  for (int it = 0; it < 10000; ++it) {
    const std::size_t i = static_cast<std::size_t>(it % kStates);
    ASSERT_EQ(dyn.Update(qs[i], vs[i]), fw::Status::kOk);
    for (int f = it % 7; f < Model::kNumFrames; f += 7) {
      ASSERT_EQ(dyn.FrameJacobian(f, &jac), fw::Status::kOk);
      ASSERT_EQ(dyn.FrameJdotV(f, &jdot_v), fw::Status::kOk);
      checksum += jac(0, 0) + jdot_v(0);
    }
    dyn.CoMJacobian(&jcom);
    ASSERT_EQ(dyn.InverseDynamics(qs[i], vs[i], as[i], &tau), fw::Status::kOk);
    ASSERT_EQ(fw::model::Integrate<Model>(qs[i], vs[i], 1e-3, &q_next), fw::Status::kOk);
    checksum += dyn.M()(6, 6) + dyn.h()(7) + dyn.Cmm()(3, 8) + jcom(0, 0) + tau(9) + q_next(3) +
                dyn.KineticEnergy() + dyn.CmmDotV()(4);
  }
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_TRUE(std::isfinite(checksum));
}

TEST(ModelAllocations, AtlasTenThousandEvaluationsAllocateNothing) { RunWithoutAllocating<AtlasRobot::Model>(); }
TEST(ModelAllocations, H2TenThousandEvaluationsAllocateNothing) { RunWithoutAllocating<H2Robot::Model>(); }
TEST(ModelAllocations, BuildRobotTenThousandEvaluationsAllocateNothing) { RunWithoutAllocating<fw::RobotModel>(); }

}  // namespace
}  // namespace model_test
