// caps_test.cc: every iterative method of the tick (and of the planner and middle level timed
// beside it) has a cap; each cap is forced here and the call still completes with a valid
// status and a usable, finite output:
//   whole-body ID QP   IdParams::max_qp_iterations (through ControllerConfig) = 1
//   estimator Riccati  the start-up gain design (DesignSteadyStateKalman) with 1 doubling
//   DDP planner        DdpConfig::max_iterations = 1 (and the hard cap kMaxDdpIterations)
//   flywheel QP        the qp::Solver cap on the flywheel's own problem (FlywheelQp fixes its
//                      cap at 4 x 120 changes internally; see the timing report for its margin)
#include <cmath>
#include <memory>

#include "firmware/controller/controller.h"
#include "firmware/controller/controller_variant.h"
#include "firmware/behaviour/hold_posture.h"
#include "firmware/behaviour/standing_posture.h"
#include "firmware/estimation/steady_state_kalman.h"
#include "firmware/middle/flywheel_qp.h"
#include "firmware/planner/com_planner.h"
#include "firmware/planner/lip_flywheel_model.h"
#include "gen/robot_model.h"
#include "gtest/gtest.h"
#include "tools/timing/planner_cases.h"

namespace {

using fw::Status;
constexpr double kMg_N = fw::RobotModel::kTotalMass_kg * 9.81;
constexpr std::int64_t kTick_ns = 1000000;

// A robot standing still in the nominal posture (joints at the standing angles, IMU upright at
// rest, half the weight on each sole). From `push_tick` on the soles report a lateral shear and
// the left sole most of the weight, as after a sideways push: the QP's friction and CoP rows
// become active.
fw::hal::SensorFrame Frame(int k, int push_tick) {
  fw::behaviour::HoldPostureConfig hold;
  (void)fw::behaviour::MakeStandingHoldConfig(&hold);
  fw::hal::SensorFrame s;
  s.t_ns = k * kTick_ns;
  s.num_joints = static_cast<std::uint16_t>(fw::RobotModel::kNumJoints);
  for (int j = 0; j < fw::RobotModel::kNumJoints; ++j) {
    auto& m = s.joints[static_cast<std::size_t>(j)];
    m.q_rad = hold.q_nominal_rad[static_cast<std::size_t>(j)];
    m.freshness.valid = true;
    m.freshness.stale = false;
  }
  s.imu.quat_wxyz = {1.0, 0.0, 0.0, 0.0};
  s.imu.accel_mps2 = {0.0, 0.0, 9.81};
  s.imu.freshness.valid = true;
  s.imu.freshness.stale = false;
  const bool pushed = k >= push_tick;
  for (int f = 0; f < 2; ++f) {
    auto& w = s.foot_wrench[static_cast<std::size_t>(f)];
    const double share = pushed ? (f == fw::hal::kLeftFoot ? 0.97 : 0.03) : 0.5;
    w.force_N = {0.0, pushed ? 0.3 * share * kMg_N : 0.0, share * kMg_N};
    w.torque_Nm = {pushed ? 60.0 : 0.0, pushed ? 30.0 : 0.0, 0.0};
    w.freshness.valid = true;
    w.freshness.stale = false;
  }
  // The pushed robot leans: the IMU is rolled by 8 degrees and turning, the left leg's joints
  // are off the posture by 0.1 rad and moving.
  if (pushed) {
    const double half = 0.5 * 8.0 * M_PI / 180.0;
    s.imu.quat_wxyz = {std::cos(half), std::sin(half), 0.0, 0.0};
    s.imu.gyro_radps = {1.0, 0.0, 0.0};
    for (int j = 0; j < 6; ++j) {
      s.joints[static_cast<std::size_t>(j)].q_rad += 0.1;
      s.joints[static_cast<std::size_t>(j)].qd_radps = 1.0;
    }
  }
  return s;
}

bool Finite(const fw::hal::CommandFrame& c) {
  for (int j = 0; j < fw::RobotModel::kNumJoints; ++j) {
    const auto& x = c.joints[static_cast<std::size_t>(j)];
    if (!std::isfinite(x.q_rad) || !std::isfinite(x.qd_radps) || !std::isfinite(x.tau_ff_Nm) ||
        !std::isfinite(x.kp_Nm_per_rad) || !std::isfinite(x.kd_Nms_per_rad)) {
      return false;
    }
  }
  return true;
}

struct RunResult {
  int max_qp_iterations = 0;
  int bad_status = 0;      // statuses other than kOk / kIterationLimit
  int non_finite = 0;      // command frames with a non-finite value
  int motors_off = 0;
  std::uint64_t qp_failures = 0;
};

// 1500 ticks of start-up (hand-over at about 1.5 s), then 500 pushed ticks.
RunResult RunController(fw::controller::Controller* rc, int cap) {
  fw::controller::ControllerConfig config;
  EXPECT_EQ(fw::controller::MakeControllerConfig(
                fw::controller::ControllerVariant{fw::behaviour::BalanceTask::kStand, true, true, 0.0}, &config),
            Status::kOk);
  if (cap > 0) config.id.max_qp_iterations = cap;
  // The pushed frames roll the IMU at 1 rad/s for 300 ticks: the fall detector would (rightly)
  // stop the controller, and this test is about the QP's cap under such load.
  config.fall.enabled = false;
  EXPECT_EQ(rc->Configure(config), Status::kOk);
  RunResult r;
  for (int k = 0; k < 2000; ++k) {
    fw::hal::CommandFrame out;
    const Status s = rc->Step(Frame(k, 1700), static_cast<std::int64_t>(k) * 1000000, &out);
    if (s != Status::kOk && s != Status::kIterationLimit) ++r.bad_status;
    if (!Finite(out)) ++r.non_finite;
    if (!out.motors_enabled) ++r.motors_off;
    if (rc->stats().wbc_ticks > 0) {
      r.max_qp_iterations = std::max(r.max_qp_iterations, rc->id_output().qp_iterations);
    }
  }
  r.qp_failures = rc->stats().qp_failure_ticks;
  return r;
}

TEST(Caps, WholeBodyQpCapKeepsTheTickValid) {
  static fw::controller::Controller free_rc, capped_rc;
  const RunResult freerun = RunController(&free_rc, 0);
  ASSERT_GT(free_rc.stats().wbc_ticks, 0u);
  EXPECT_EQ(freerun.bad_status, 0);
  EXPECT_EQ(freerun.qp_failures, 0u);
  // The pushed frames need more than one active-set change (else the cap below forces nothing).
  ASSERT_GE(freerun.max_qp_iterations, 2);

  const RunResult capped = RunController(&capped_rc, 1);
  const auto& st = capped_rc.stats();
  EXPECT_GT(capped.qp_failures, 0u) << "the cap of 1 change was never reached";
  EXPECT_EQ(st.last_qp_status == Status::kIterationLimit || st.fallbacks > 0, true);
  EXPECT_LE(capped.max_qp_iterations, 1);
  // Every tick completed: a valid status, finite commands, motors on (the controller keeps the
  // previous torques for up to max_qp_failure_ticks, then falls back to the hold posture).
  EXPECT_EQ(capped.bad_status, 0);
  EXPECT_EQ(capped.non_finite, 0);
  EXPECT_EQ(capped.motors_off, 0);
}

TEST(Caps, EstimatorRiccatiDesignCapReturnsTheLastIterate) {
  // A constant-velocity state with a slow bias (dt = 1 ms), position measured: the doubling
  // converges in a handful of steps; one step is not enough.
  fw::Mat<3, 3> f;
  f << 1.0, 1e-3, 0.0, 0.0, 1.0, 1e-3, 0.0, 0.0, 1.0;
  fw::Mat<1, 3> h;
  h << 1.0, 0.0, 0.0;
  fw::Mat<3, 3> q = fw::Mat<3, 3>::Zero();
  q.diagonal() << 1e-8, 1e-6, 1e-10;
  fw::Mat<1, 1> r;
  r << 1e-4;
  fw::estimation::SteadyStateKalman<3, 1> full, capped;
  ASSERT_EQ((fw::estimation::DesignSteadyStateKalman<3, 1>(f, h, q, r, 64, 1e-13, &full)), Status::kOk);
  EXPECT_GT(full.iterations, 1);
  EXPECT_EQ((fw::estimation::DesignSteadyStateKalman<3, 1>(f, h, q, r, 1, 1e-13, &capped)), Status::kIterationLimit);
  EXPECT_EQ(capped.iterations, 1);
  EXPECT_TRUE(capped.gain.allFinite());
}

class NoHooks final : public fw::timing::CaseHooks {
 public:
  void Before(std::uint64_t) override {}
  void After(std::uint64_t, Status s) override { last = s; }
  Status last = Status::kNotReady;
};

TEST(Caps, DdpIterationCapGivesAValidPlan) {
  // The harness' replans with the default cap: all converge (kOk); with one iteration: every
  // replan stops at the cap with kIterationLimit and a valid plan (RunDdpCases counts the
  // calls without one).
  NoHooks hooks;
  EXPECT_EQ(fw::timing::RunDdpCases(fw::probe::Probe{}, &hooks, 0), 0);
  EXPECT_EQ(hooks.last, Status::kOk);
  EXPECT_EQ(fw::timing::RunDdpCases(fw::probe::Probe{}, &hooks, 1), 0);
  EXPECT_EQ(hooks.last, Status::kIterationLimit);
  // A plan from the capped planner samples to finite values.
  static fw::planner::PointMassPlanner planner;
  static fw::planner::PointMassPlanner::Plan plan;
  planner.config.max_iterations = 1;
  fw::planner::PlanRequest req;
  req.horizon_s = 3.0;
  for (int i = 0; i < 4; ++i) {
    fw::planner::Footstep fs;
    fs.side = i % 2 == 0 ? fw::planner::FootSide::kLeft : fw::planner::FootSide::kRight;
    fs.pos_m = fw::Vec3(0.3 * i, i % 2 == 0 ? 0.1 : -0.1, 0.0);
    fs.touchdown_s = 0.6 * i;
    ASSERT_EQ(req.footsteps.PushBack(fs), Status::kOk);
  }
  fw::planner::PointMassModel::State x0;
  x0 << 0.0, 0.0, 0.88, 0.25, 0.5, 0.0;
  fw::planner::DdpReport rep;
  EXPECT_EQ(planner.MakePlan(req, x0, plan, &rep), Status::kIterationLimit);
  EXPECT_EQ(rep.iterations, 1);
  ASSERT_TRUE(plan.valid);
  fw::planner::PlanSample<fw::planner::PointMassModel> s;
  ASSERT_EQ(plan.Sample(1.0, s), Status::kOk);
  EXPECT_TRUE(s.x.allFinite());
  // The configuration cannot ask for more than the hard cap.
  planner.config.max_iterations = fw::planner::kMaxDdpIterations + 1;
  EXPECT_NE(planner.MakePlan(req, x0, plan, &rep), Status::kOk);
}

TEST(Caps, FlywheelQpProblemHonoursASolverCap) {
  static fw::middle::FlywheelQp qp;
  const fw::planner::LipFlywheelModel model;
  ASSERT_EQ(qp.SetModel(model, fw::planner::LipFlywheelModel::DefaultR()), Status::kOk);
  fw::middle::FlywheelQpInput in;
  for (auto& u : in.u_ref) u.setZero();
  // The harness' terminal value and a push of 0.8 m/s: CoP and angle rows bind.
  Eigen::Matrix4d l;
  l << 30, 0, 0, 0, 1, 2, 0, 0, 8, 0.5, 6, 0, 0.2, 0.6, 0.1, 1.5;
  in.v_terminal = l * l.transpose();
  in.x1 = fw::Vec4(0.0, 0.0, 0.8, 0.0);
  fw::middle::FlywheelQpOutput out;
  ASSERT_EQ(qp.Solve(in, out), Status::kOk);
  ASSERT_GE(out.qp_iterations, 2);
  EXPECT_LT(out.qp_iterations, 4 * fw::middle::kFlywheelVariables);  // FlywheelQp's own cap
  // The same problem with the solver capped at one change: kIterationLimit, finite result.
  static fw::middle::FlywheelQp::SolverType solver;
  static fw::middle::FlywheelQp::ResultType result;
  fw::qp::Options o;
  o.max_iterations = 1;
  EXPECT_EQ(solver.Solve(qp.last_problem(), o, &result), Status::kIterationLimit);
  EXPECT_TRUE(result.x.allFinite());
}

}  // namespace
