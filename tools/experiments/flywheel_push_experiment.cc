// flywheel_push_experiment.cc: LIPFM plant (RK4), DDP/LQR plan, clamped policy or flywheel QP.
#include "tools/experiments/flywheel_push_experiment.h"

#include <cmath>
#include <memory>

#include "firmware/planner/com_planner.h"

namespace experiments {

using fw::Status;
using fw::Vec2;
using fw::Vec4;

FlywheelPushOptions MakeFlywheelPush(int axis, double force_N, FlywheelController controller,
                                     double torque_max_Nm, double angle_max_rad) {
  FlywheelPushOptions o;
  o.axis = axis;
  o.force_N = force_N;
  o.controller = controller;
  const double half = axis == 0 ? 0.12 : 0.04;
  o.limits.cop_min_m = -half;
  o.limits.cop_max_m = half;
  o.limits.torque_max_Nm = torque_max_Nm;
  o.limits.angle_max_rad = angle_max_rad;
  return o;
}

namespace {

// Continuous LIPFM with an external force: xdd = g/z (x - p) + tau/(m z) + F/m, thetadd = tau/I.
Vec4 Derivative(const fw::planner::LipFlywheelModel& m, const Vec4& s, const Vec2& u, double f) {
  Vec4 d;
  d << s(2), s(3),
      m.gravity_mps2 / m.com_height_m * (s(0) - u(0)) + u(1) / (m.mass_kg * m.com_height_m) +
          f / m.mass_kg,
      u(1) / m.inertia_kgm2;
  return d;
}

Vec4 Rk4(const fw::planner::LipFlywheelModel& m, const Vec4& s, const Vec2& u, double f,
         double h) {
  const Vec4 k1 = Derivative(m, s, u, f);
  const Vec4 k2 = Derivative(m, s + 0.5 * h * k1, u, f);
  const Vec4 k3 = Derivative(m, s + 0.5 * h * k2, u, f);
  const Vec4 k4 = Derivative(m, s + h * k3, u, f);
  return s + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace

FlywheelPushResult RunFlywheelPush(const FlywheelPushOptions& o) {
  FlywheelPushResult res;
  auto planner = std::make_unique<fw::planner::FlywheelPlanner>();
  auto plan = std::make_unique<fw::planner::FlywheelPlanner::Plan>();
  auto qp = std::make_unique<fw::middle::FlywheelQp>();
  fw::planner::LipFlywheelModel& model = planner->model;
  model.axis = o.axis;
  model.inertia_kgm2 = o.axis == 0 ? 11.0 : 23.0;  // I_s, I_c (5.3.2)
  (void)qp->SetModel(model, planner->cost.r);
  // Balance at the centre of the left foot: a fixed-point plan (the high level reduces to LQR).
  fw::planner::PlanRequest r;
  r.horizon_s = 5.0;
  r.com_height_m = model.com_height_m;
  fw::planner::Footstep foot;
  (void)r.footsteps.PushBack(foot);
  Vec4 x = Vec4::Zero();
  if (planner->MakePlan(r, x, *plan) != Status::kOk) return res;

  fw::middle::FlywheelQpInput in;
  fw::middle::FlywheelQpOutput out;
  in.limits = o.limits;
  const int n = static_cast<int>(std::round(o.end_s / o.sim_dt_s));
  const int push_begin = static_cast<int>(std::round(o.push_start_s / o.sim_dt_s));
  const int push_end = push_begin + static_cast<int>(std::round(o.push_duration_s / o.sim_dt_s));
  for (int k = 0; k < n; ++k) {
    const double t = k * o.sim_dt_s;
    Vec2 u;
    if (o.controller == FlywheelController::kDdpPolicy) {
      // Control constraints enforced after the linear policy of Eq. 2.3 (5.3.2).
      (void)plan->Policy(t, x, u);
      u(0) = std::fmin(std::fmax(u(0), o.limits.cop_min_m), o.limits.cop_max_m);
      u(1) = std::fmin(std::fmax(u(1), -o.limits.torque_max_Nm), o.limits.torque_max_Nm);
    } else {
      in.x1 = x;
      (void)fw::middle::SampleFlywheelPlan(*plan, t, in);
      if (qp->Solve(in, out) != Status::kOk) ++res.qp_failures;
      u = out.u_now;
    }
    res.ticks.push_back(FlywheelTick{t, x, u});
    const double f = (k >= push_begin && k < push_end) ? o.force_N : 0.0;
    x = Rk4(model, x, u, f, o.sim_dt_s);
    res.max_abs_angle_rad = std::fmax(res.max_abs_angle_rad, std::fabs(x(1)));
    res.max_com_offset_m = std::fmax(res.max_com_offset_m, std::fabs(x(0)));
    if (!x.allFinite() || std::fabs(x(0)) > 0.5) {
      res.fell = true;
      break;
    }
  }
  res.angle_limit_exceeded = res.max_abs_angle_rad > o.limits.angle_max_rad + 1e-6;
  res.final_com_offset_m = std::fabs(x(0));
  res.final_angle_rad = x(1);
  // Balance regained: never fell, the flywheel stayed within its angle limit, and at the end the
  // CoM rests over the foot centre (1 cm, 1 cm/s). The flywheel's slow return to upright (its
  // weight in Q is 0.01) is reported, not required.
  res.recovered = !res.fell && !res.angle_limit_exceeded && std::fabs(x(0)) < 0.01 &&
                  std::fabs(x(2)) < 0.01;
  return res;
}

}  // namespace experiments
