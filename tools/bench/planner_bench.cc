// planner_bench.cc: timing of the high level (DDP 3D three-footstep plan, LIPM replan) and the
// middle level (foot placement QP, step timing search, flywheel QP with 120 variables).
#include <benchmark/benchmark.h>

#include <memory>

#include "firmware/behaviour/flywheel_balance.h"
#include "firmware/middle/flywheel_qp.h"
#include "firmware/middle/foot_placement_qp.h"
#include "firmware/middle/step_timing.h"
#include "firmware/middle/value_samples.h"
#include "firmware/planner/com_planner.h"
#include "tools/bench/planner_workloads.h"

namespace {

using fw::Vec2;
using fw::Vec4;
namespace pl = fw::planner;
namespace mid = fw::middle;

using fw::bench::ThreeStepRequest;

void BM_Ddp3DThreeFootsteps(benchmark::State& state) {
  auto planner = std::make_unique<pl::PointMassPlanner>();
  auto plan = std::make_unique<pl::PointMassPlanner::Plan>();
  const pl::PlanRequest r = ThreeStepRequest();
  pl::PointMassModel::State x0;
  x0 << 0.0, 0.0, 0.88, 0.0, 0.0, 0.0;
  pl::DdpReport rep;
  for (auto _ : state) {
    benchmark::DoNotOptimize(planner->MakePlan(r, x0, *plan, &rep));
  }
  state.counters["knots"] = plan->n_knots;
  state.counters["iterations"] = rep.iterations;
}
BENCHMARK(BM_Ddp3DThreeFootsteps)->Unit(benchmark::kMicrosecond);

void BM_LipmReplan(benchmark::State& state) {
  auto planner = std::make_unique<pl::LipmPlanner>();
  auto plan = std::make_unique<pl::LipmPlanner::Plan>();
  const pl::PlanRequest r = ThreeStepRequest();
  pl::LipmModel::State x0(0.0, 0.0, 0.1, 0.2);
  for (auto _ : state) {
    benchmark::DoNotOptimize(planner->MakePlan(r, x0, *plan));
  }
  state.counters["knots"] = plan->n_knots;
}
BENCHMARK(BM_LipmReplan)->Unit(benchmark::kMicrosecond);

// A walk-in-place plan and the samples of the stance after the touchdown at 0.5 s.
struct MiddleSetup {
  std::unique_ptr<pl::LipmPlanner> planner = std::make_unique<pl::LipmPlanner>();
  std::unique_ptr<pl::LipmPlanner::Plan> plan = std::make_unique<pl::LipmPlanner::Plan>();
  mid::ValueSamples samples{};
  mid::FootPlacementInput in{};
  MiddleSetup() {
    pl::PlanRequest r;
    r.horizon_s = 2.5;
    for (int i = 0; i < 6; ++i) {
      pl::Footstep f;
      const bool left = i % 2 == 0;
      f.side = left ? pl::FootSide::kLeft : pl::FootSide::kRight;
      f.pos_m = fw::Vec3(0.0, left ? 0.17 : -0.17, 0.0);
      f.touchdown_s = 0.5 * i;
      (void)r.footsteps.PushBack(f);
    }
    (void)planner->MakePlan(r, pl::LipmModel::State(0.0, 0.0, 0.0, 0.35), *plan);
    (void)mid::SampleLipmPlan(*plan, 0.5, 0.5, samples);
    pl::PlanSample<pl::LipmModel> s;
    (void)plan->Sample(0.2, s);
    in.com = s.x;
    in.com(3) += 0.3;  // pushed: the box bound becomes active
    in.stance_xy_m = Vec2(0.0, 0.17);
    in.time_to_touchdown_s = 0.3;
    in.planned_xy_m = Vec2(0.0, -0.17);
    in.samples = &samples;
  }
};

void BM_FootPlacementQp(benchmark::State& state) {
  MiddleSetup setup;
  mid::FootPlacementQp qp;
  mid::FootPlacementOutput out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(qp.Solve(setup.in, out));
  }
}
BENCHMARK(BM_FootPlacementQp);

void BM_StepTimingSearch(benchmark::State& state) {
  MiddleSetup setup;
  auto opt = std::make_unique<mid::StepTimingOptimizer>();
  mid::StepTimingInput in;
  in.placement = setup.in;
  in.bounds = mid::StepTimingBounds(0.3);
  mid::StepTimingOutput out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(opt->Solve(in, out));
  }
  state.counters["evaluations"] = out.evaluations;
}
BENCHMARK(BM_StepTimingSearch)->Unit(benchmark::kMicrosecond);

// Flywheel QP after a sideways push, a new state every call. Arg 0: constant terminal V (as in
// the fixed-point balance of 5.3.2, where the sampled V_xx is bitwise constant): G is unchanged
// and the solver hot-starts. Arg 1: V changes every call by up to 1e-4 relative (a walking
// plan), exact: G is reassembled and refactorised. Arg 2: the same V changes with the terminal
// hold at eps = 1e-3 (FlywheelQp::SetTerminalHold): V is held, G unchanged, hot start.
void BM_FlywheelQp(benchmark::State& state) {
  static mid::FlywheelQp qp;
  pl::LipFlywheelModel model;
  (void)qp.SetModel(model, pl::LipFlywheelModel::DefaultR());
  (void)qp.SetTerminalHold(state.range(0) == 2 ? 1e-3 : 0.0);
  mid::FlywheelQpInput in;
  for (auto& u : in.u_ref) u.setZero();
  Eigen::Matrix4d l;
  l << 30, 0, 0, 0, 1, 2, 0, 0, 8, 0.5, 6, 0, 0.2, 0.6, 0.1, 1.5;
  in.v_terminal = l * l.transpose();
  mid::FlywheelQpOutput out;
  int k = 0;
  for (auto _ : state) {
    in.x1 = Vec4(0.0, 0.0, 0.3 + 1e-4 * (k % 100), 0.0);
    if (state.range(0) >= 1) in.v_terminal(0, 0) = 900.0 + 1e-3 * (k % 100);
    ++k;
    benchmark::DoNotOptimize(qp.Solve(in, out));
  }
  state.counters["qp_iterations"] = out.qp_iterations;
  state.counters["held"] = out.terminal_held ? 1 : 0;
}
BENCHMARK(BM_FlywheelQp)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// The standing controller's flywheel step (firmware/behaviour/flywheel_balance.h): both planes'
// QPs per call, as every tick on one foot. Arg 0: balanced at rest; arg 1: just after a forward
// push (0.35 m/s, the CoP bound and the angle rows active), a new state every call.
void BM_FlywheelBalanceStep(benchmark::State& state) {
  static fw::behaviour::FlywheelBalance f;
  fw::behaviour::FlywheelBalanceConfig c;
  c.enabled = true;
  (void)f.Configure(c, 174.3, 1.15, 9.81);
  fw::behaviour::FlywheelBalanceInput in;
  in.com_m = fw::Vec3(0.0, 0.1, 1.15);
  in.reference_xy_m = fw::Vec2(0.0, 0.1);
  in.support_min_xy_m = fw::Vec2(-0.1, 0.05);
  in.support_max_xy_m = fw::Vec2(0.12, 0.15);
  in.com_height_m = 1.15;
  in.dt_s = 0.0;  // the flywheel state stays put: every call sees the same situation
  fw::behaviour::FlywheelBalanceOutput out;
  int k = 0;
  for (auto _ : state) {
    in.com_vel_mps.x() = state.range(0) == 1 ? 0.35 + 1e-4 * (k % 100) : 1e-6 * (k % 100);
    ++k;
    benchmark::DoNotOptimize(f.Step(in, &out));
  }
  state.counters["qp_iterations"] = out.qp_iterations;
}
BENCHMARK(BM_FlywheelBalanceStep)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
