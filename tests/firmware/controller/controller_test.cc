// controller_test.cc: the top-level controller on synthetic sensor frames of a robot standing
// still (no plant): modes and their timing, the hand-over blend, fallback on QP failures and on
// an invalid estimate, bad configuration, determinism and zero allocations; and the exactness
// of the command blend.
#include "firmware/controller/controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "firmware/behaviour/standing_posture.h"
#include "firmware/controller/command_blend.h"
#include "tests/support/alloc_counter.h"

namespace fw::controller {
namespace {

constexpr double kMg = RobotModel::kTotalMass_kg * 9.81;
constexpr hal::TimeNs kTick_ns = 1000000;

// The actuator law of hal::JointCommand at a measured state.
double Law(const hal::JointCommand& c, double q, double qd) {
  return c.kp_Nm_per_rad * (c.q_rad - q) + c.kd_Nms_per_rad * (c.qd_radps - qd) + c.tau_ff_Nm;
}

// A robot standing still in the nominal posture: joints at the standing angles, IMU upright at
// rest (specific force +g), each sole carrying half the weight at its centre.
hal::SensorFrame StandingFrame(hal::TimeNs t_ns) {
  behaviour::HoldPostureConfig hold;
  (void)behaviour::MakeStandingHoldConfig(&hold);
  hal::SensorFrame s;
  s.t_ns = t_ns;
  s.num_joints = static_cast<std::uint16_t>(RobotModel::kNumJoints);
  for (int j = 0; j < RobotModel::kNumJoints; ++j) {
    hal::JointMeasurement& m = s.joints[static_cast<std::size_t>(j)];
    m.q_rad = hold.q_nominal_rad[static_cast<std::size_t>(j)];
    m.freshness.valid = true;
    m.freshness.stale = false;
  }
  s.imu.quat_wxyz = {1.0, 0.0, 0.0, 0.0};
  s.imu.accel_mps2 = {0.0, 0.0, 9.81};
  s.imu.freshness.valid = true;
  s.imu.freshness.stale = false;
  for (auto& w : s.foot_wrench) {
    w.force_N = {0.0, 0.0, 0.5 * kMg};
    w.freshness.valid = true;
    w.freshness.stale = false;
  }
  return s;
}

ControllerConfig StandConfig() {
  ControllerConfig c;
  EXPECT_EQ(MakeDefaultControllerConfig(behaviour::BalanceTask::kStand, &c), Status::kOk);
  return c;
}

TEST(CommandBlend, IsTheExactMixOfTheTwoLaws) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 200; ++trial) {
    hal::CommandFrame a, b, out;
    a.num_joints = b.num_joints = 3;
    for (int j = 0; j < 3; ++j) {
      a.joints[j] = {u(rng), u(rng), trial % 3 == 0 && j == 0 ? 0.0 : 100 + 50 * u(rng), 5 + u(rng), 30 * u(rng)};
      b.joints[j] = {u(rng), u(rng), trial % 5 == 0 ? 0.0 : 80 + 30 * u(rng), trial % 7 == 0 ? 0.0 : 4 + u(rng), 30 * u(rng)};
    }
    const double beta = 0.5 + 0.5 * u(rng) / 2.0;
    BlendCommands(a, b, beta, &out);
    ASSERT_EQ(out.num_joints, 3);
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 5; ++k) {
        const double q = u(rng), qd = u(rng);
        const double expected = (1 - beta) * Law(a.joints[j], q, qd) + beta * Law(b.joints[j], q, qd);
        EXPECT_NEAR(Law(out.joints[j], q, qd), expected, 1e-9 * (1.0 + std::fabs(expected))) << "N m";
      }
    }
  }
  hal::CommandFrame a, b, out;
  a.num_joints = b.num_joints = 1;
  a.joints[0].tau_ff_Nm = 1.0;
  b.joints[0].tau_ff_Nm = 3.0;
  BlendCommands(a, b, 7.0, &out);  // clamped to 1
  EXPECT_EQ(out.joints[0].tau_ff_Nm, 3.0);
  BlendCommands(a, b, -1.0, &out);
  EXPECT_EQ(out.joints[0].tau_ff_Nm, 1.0);
}

TEST(Controller, UnconfiguredDisablesTheMotors) {
  static Controller c;
  hal::CommandFrame out;
  out.motors_enabled = true;
  EXPECT_EQ(c.Step(StandingFrame(0), 0, &out), Status::kNotReady);
  EXPECT_FALSE(out.motors_enabled);
  EXPECT_EQ(c.mode(), ControllerMode::kUnconfigured);
}

TEST(Controller, RejectsBadConfiguration) {
  static Controller c;
  ControllerConfig cfg = StandConfig();
  cfg.handover_s = -1.0;
  EXPECT_EQ(c.Configure(cfg), Status::kInvalidInput);
  cfg = StandConfig();
  cfg.joint.gains[3].kqd_Nms_per_rad = -1.0;
  EXPECT_EQ(c.Configure(cfg), Status::kInvalidInput);
  cfg = StandConfig();
  cfg.id.mu = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.Configure(cfg), Status::kInvalidInput);
  EXPECT_EQ(c.mode(), ControllerMode::kUnconfigured);
  EXPECT_EQ(c.Configure(StandConfig()), Status::kOk);
  EXPECT_EQ(c.mode(), ControllerMode::kStartup);
}

// Runs ticks 0..n-1 of the standing frame; records the first tick of each mode.
struct ModeTimes {
  int handover = -1, balance = -1, fallback = -1;
};
ModeTimes RunStanding(Controller* c, int n, double* max_step_Nm = nullptr, int from = 0) {
  ModeTimes m;
  hal::CommandFrame out;
  std::array<double, hal::kMaxJoints> prev{};
  for (int k = from; k < from + n; ++k) {
    const hal::SensorFrame s = StandingFrame(k * kTick_ns);
    (void)c->Step(s, k * kTick_ns, &out);
    if (c->mode() == ControllerMode::kHandover && m.handover < 0) m.handover = k;
    if (c->mode() == ControllerMode::kBalance && m.balance < 0) m.balance = k;
    if (c->mode() == ControllerMode::kFallback && m.fallback < 0) m.fallback = k;
    if (max_step_Nm != nullptr) {
      for (int j = 0; j < RobotModel::kNumJoints; ++j) {
        const hal::JointMeasurement& jm = s.joints[static_cast<std::size_t>(j)];
        const double tau = Law(out.joints[static_cast<std::size_t>(j)], jm.q_rad, jm.qd_radps);
        if (k > from) *max_step_Nm = std::fmax(*max_step_Nm, std::fabs(tau - prev[static_cast<std::size_t>(j)]));
        prev[static_cast<std::size_t>(j)] = tau;
      }
    }
  }
  return m;
}

TEST(Controller, StartsInHoldPostureThenHandsOverToWholeBodyControl) {
  static Controller c;
  ASSERT_EQ(c.Configure(StandConfig()), Status::kOk);
  double max_step = 0.0;
  const ModeTimes m = RunStanding(&c, 2500, &max_step);
  // Hold ramp 1 s, then 0.5 s of hold with a valid estimate and both feet loaded.
  EXPECT_NEAR(m.handover, 1500, 2);
  EXPECT_NEAR(m.balance - m.handover, 300, 2) << "handover_s = 0.3";
  EXPECT_EQ(m.fallback, -1);
  EXPECT_EQ(c.mode(), ControllerMode::kBalance);
  EXPECT_EQ(c.stats().qp_failure_ticks, 0u);
  // The tick that decides the hand-over still sends the hold posture; the QP runs from the next.
  EXPECT_EQ(c.stats().wbc_ticks, static_cast<std::uint64_t>(2500 - 1 - m.handover));
  EXPECT_EQ(c.id_output().status, Status::kOk);
  // The ID carries the weight on the two soles, and the commands use the servo law's torque.
  EXPECT_NEAR(c.id_output().wrench_world(2) + c.id_output().wrench_world(8), kMg, 0.05 * kMg);
  const int knee = model::FindJoint<RobotModel>("l_leg_kny");
  EXPECT_NEAR(c.id_output().tau_Nm[knee], c.id_output().tau_Nm[model::FindJoint<RobotModel>("r_leg_kny")], 5.0);
  EXPECT_GT(std::fabs(c.id_output().tau_Nm[knee]), 20.0) << "the bent knee carries load";
  // The blend spreads the change from the hold posture's torque (zero at the nominal posture)
  // to the whole-body torque over 300 ticks: no step above 2 % of the largest ID torque.
  const double tau_max = c.id_output().tau_Nm.cwiseAbs().maxCoeff();
  EXPECT_LT(max_step, 0.02 * tau_max + 1.0) << "N m per tick (largest ID torque " << tau_max << " N m)";
}

TEST(Controller, DisabledBalanceStaysInHoldPosture) {
  static Controller c;
  ControllerConfig cfg = StandConfig();
  cfg.balance_enabled = false;
  ASSERT_EQ(c.Configure(cfg), Status::kOk);
  const ModeTimes m = RunStanding(&c, 3000);
  EXPECT_EQ(m.handover, -1);
  EXPECT_EQ(c.mode(), ControllerMode::kStartup);
  EXPECT_EQ(c.stats().wbc_ticks, 0u);
}

TEST(Controller, FallsBackToHoldPostureAfterRepeatedQpFailures) {
  static Controller c;
  ControllerConfig cfg = StandConfig();
  // A QP that cannot finish: the Fz caps bind (two active rows needed), one change allowed.
  cfg.id.fz_max_N = 50.0;
  cfg.id.max_qp_iterations = 1;
  ASSERT_EQ(c.Configure(cfg), Status::kOk);
  const ModeTimes m = RunStanding(&c, 1600);
  ASSERT_GE(m.handover, 0);
  // The QP runs from the tick after the hand-over decision; three failed ticks keep the
  // previous torques, the fourth enters the fallback.
  EXPECT_EQ(m.fallback, m.handover + 4);
  EXPECT_EQ(c.mode(), ControllerMode::kFallback);
  EXPECT_EQ(c.stats().fallbacks, 1u);
  EXPECT_EQ(c.stats().fallback_reason, FallbackReason::kQpFailure);
  EXPECT_EQ(c.stats().max_consecutive_qp_failures, 4);
  EXPECT_EQ(c.stats().last_qp_status, Status::kIterationLimit);
  // Hold posture commands from then on: its gains, no whole-body torque.
  hal::CommandFrame out;
  (void)c.Step(StandingFrame(1700 * kTick_ns), 1700 * kTick_ns, &out);
  behaviour::HoldPostureConfig hold;
  ASSERT_EQ(behaviour::MakeStandingHoldConfig(&hold), Status::kOk);
  for (int j = 0; j < RobotModel::kNumJoints; ++j) {
    EXPECT_EQ(out.joints[j].kp_Nm_per_rad, hold.kp_Nm_per_rad[j]);
    EXPECT_EQ(out.joints[j].tau_ff_Nm, 0.0);
  }
  EXPECT_TRUE(out.motors_enabled);
}

TEST(Controller, FallsBackWhenTheEstimateStaysInvalid) {
  static Controller c;
  ASSERT_EQ(c.Configure(StandConfig()), Status::kOk);
  const ModeTimes m = RunStanding(&c, 2000);
  ASSERT_EQ(c.mode(), ControllerMode::kBalance);
  ASSERT_LT(m.balance, 2000);
  hal::CommandFrame out;
  int fallback_tick = -1;
  for (int k = 2000; k < 2100; ++k) {
    hal::SensorFrame s = StandingFrame(k * kTick_ns);
    s.imu.quat_wxyz[0] = std::numeric_limits<double>::quiet_NaN();
    (void)c.Step(s, k * kTick_ns, &out);
    for (int j = 0; j < RobotModel::kNumJoints; ++j) {
      const hal::JointCommand& jc = out.joints[static_cast<std::size_t>(j)];
      ASSERT_TRUE(std::isfinite(jc.q_rad) && std::isfinite(jc.qd_radps) && std::isfinite(jc.tau_ff_Nm)) << k;
    }
    if (c.mode() == ControllerMode::kFallback && fallback_tick < 0) fallback_tick = k;
  }
  // max_estimator_invalid_ticks = 20: the 21st invalid tick falls back.
  EXPECT_EQ(fallback_tick, 2020);
  EXPECT_EQ(c.stats().fallback_reason, FallbackReason::kEstimatorInvalid);
}

TEST(Controller, SameInputsGiveBitIdenticalCommands) {
  static Controller a, b;
  ASSERT_EQ(a.Configure(StandConfig()), Status::kOk);
  ASSERT_EQ(b.Configure(StandConfig()), Status::kOk);
  hal::CommandFrame oa, ob;
  for (int k = 0; k < 2200; ++k) {
    hal::SensorFrame s = StandingFrame(k * kTick_ns);
    s.joints[5].q_rad += 1e-3 * std::sin(0.01 * k);  // something that moves
    (void)a.Step(s, k * kTick_ns, &oa);
    (void)b.Step(s, k * kTick_ns, &ob);
    for (int j = 0; j < RobotModel::kNumJoints; ++j) {
      ASSERT_EQ(oa.joints[j].tau_ff_Nm, ob.joints[j].tau_ff_Nm) << "tick " << k;
      ASSERT_EQ(oa.joints[j].qd_radps, ob.joints[j].qd_radps) << "tick " << k;
      ASSERT_EQ(oa.joints[j].q_rad, ob.joints[j].q_rad) << "tick " << k;
    }
  }
  EXPECT_EQ(a.mode(), ControllerMode::kBalance);
}

TEST(Controller, NoAllocationsOverTenThousandTicks) {
  static Controller c;
  ASSERT_EQ(c.Configure(StandConfig()), Status::kOk);
  hal::CommandFrame out;
  static hal::SensorFrame frames[2];
  test_support::AllocationCounter counter;
  for (int k = 0; k < 10000; ++k) {
    frames[0] = StandingFrame(k * kTick_ns);
    (void)c.Step(frames[0], k * kTick_ns, &out);
  }
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_EQ(c.mode(), ControllerMode::kBalance);
  EXPECT_EQ(c.stats().wbc_ticks, 8499u);
}

}  // namespace
}  // namespace fw::controller

namespace fw::controller {
namespace {

// The same with fixed-delay compensation on (T = 2): the prediction allocates nothing either,
// and it ran in every whole-body tick.
TEST(Controller, NoAllocationsWithDelayCompensation) {
  static Controller c;
  ControllerConfig config = StandConfig();
  config.delay_compensation = true;
  config.delay.delay_ticks = 2;
  ASSERT_EQ(c.Configure(config), Status::kOk);
  hal::CommandFrame out;
  static hal::SensorFrame frame;
  test_support::AllocationCounter counter;
  for (int k = 0; k < 3000; ++k) {
    frame = StandingFrame(k * kTick_ns);
    (void)c.Step(frame, k * kTick_ns, &out);
  }
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_EQ(c.mode(), ControllerMode::kBalance);
  EXPECT_EQ(c.delay_predictor().stats().predictions, c.stats().wbc_ticks);
  EXPECT_EQ(c.delay_predictor().stats().fallbacks, 0u);
}

}  // namespace
}  // namespace fw::controller
