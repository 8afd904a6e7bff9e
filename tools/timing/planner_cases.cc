// planner_cases.cc: DDP replans and flywheel QP solves for fw-timing --planner.
#include "tools/timing/planner_cases.h"

#include <Eigen/Dense>

#include "firmware/middle/flywheel_qp.h"
#include "firmware/planner/com_planner.h"
#include "firmware/planner/lip_flywheel_model.h"
#include "firmware/probe/tick_probe.h"
#include "tools/bench/planner_workloads.h"

namespace fw::timing {
namespace {

namespace pl = fw::planner;
namespace mid = fw::middle;

// Large workspaces are statics (the DDP buffers are about 0.5 MB).
pl::PointMassPlanner g_planner;
pl::PointMassPlanner::Plan g_plan;
mid::FlywheelQp g_flywheel;

using fw::bench::ThreeStepRequest;

}  // namespace

int RunDdpCases(const probe::Probe& probe, CaseHooks* hooks, int ddp_max_iterations, int calls) {
  g_planner.config.max_iterations = ddp_max_iterations > 0 ? ddp_max_iterations : pl::DdpConfig{}.max_iterations;
  const int n = calls > 0 && calls < kDdpCases ? calls : kDdpCases;
  const pl::PlanRequest request = ThreeStepRequest();
  int bad = 0;
  for (int i = 0; i < n; ++i) {
    // CoM at 0.88 m over the stance region, pushed: lateral 0..0.5 m/s, forward 0..0.25 m/s.
    const double push = static_cast<double>(i) / static_cast<double>(kDdpCases - 1);
    pl::PointMassModel::State x0;
    x0 << 0.0, 0.0, 0.88, 0.25 * push, 0.5 * push, 0.0;
    pl::DdpReport report;
    hooks->Before(static_cast<std::uint64_t>(i));
    Status st;
    {
      const probe::Scope mark(probe, probe::Component::kPlanner);
      st = g_planner.MakePlan(request, x0, g_plan, &report);
    }
    probe.Count(probe::Counter::kDdpIterations, report.iterations);
    hooks->After(static_cast<std::uint64_t>(i), st);
    if (st != Status::kOk && st != Status::kIterationLimit) ++bad;
    if (!g_plan.valid && st == Status::kIterationLimit) ++bad;
  }
  return bad;
}

int RunFlywheelCases(const probe::Probe& probe, CaseHooks* hooks, int calls) {
  const int n = calls > 0 && calls < kFlywheelCases ? calls : kFlywheelCases;
  const pl::LipFlywheelModel model;
  int bad = g_flywheel.SetModel(model, pl::LipFlywheelModel::DefaultR()) == Status::kOk ? 0 : 1;
  mid::FlywheelQpInput in;
  for (auto& u : in.u_ref) u.setZero();
  // A positive definite terminal value Hessian L L' (the bench's), scaled a little every call.
  Eigen::Matrix4d l;
  l << 30, 0, 0, 0, 1, 2, 0, 0, 8, 0.5, 6, 0, 0.2, 0.6, 0.1, 1.5;
  const Mat4 v = l * l.transpose();
  mid::FlywheelQpOutput out;
  for (int i = 0; i < n; ++i) {
    const double push = static_cast<double>(i) / static_cast<double>(kFlywheelCases - 1);
    in.x1 = Vec4(0.0, 0.0, 0.5 * push, 0.0);  // x [m], theta [rad], xd [m/s], thetad [rad/s]
    in.v_terminal = v * (1.0 + 1e-3 * i);
    hooks->Before(static_cast<std::uint64_t>(i));
    Status st;
    {
      const probe::Scope mark(probe, probe::Component::kMiddleLevel);
      st = g_flywheel.Solve(in, out);
    }
    probe.Count(probe::Counter::kMiddleQpIterations, out.qp_iterations);
    hooks->After(static_cast<std::uint64_t>(i), st);
    if (st != Status::kOk) ++bad;
  }
  return bad;
}

}  // namespace fw::timing
