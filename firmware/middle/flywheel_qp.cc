// flywheel_qp.cc: assembling and solving the LIPFM receding-horizon QP.
#include "firmware/middle/flywheel_qp.h"

#include <algorithm>
#include <cmath>

template class fw::qp::Solver<fw::middle::kFlywheelVariables, 0, fw::middle::kFlywheelAngleRows>;

namespace fw::middle {

namespace {
constexpr int kN = kFlywheelHorizon;
constexpr int kTheta = 1;  // index of the flywheel angle in the LIPFM state
}  // namespace

Status FlywheelQp::SetModel(const planner::LipFlywheelModel& model, const Mat2& r_weight) {
  const Mat4 a = model.A();
  const Mat<4, 2> b = model.B();
  if (!a.allFinite() || !b.allFinite() || !r_weight.allFinite() || !(r_weight(0, 0) > 0.0) ||
      !(r_weight(1, 1) > 0.0)) {
    ready_ = false;
    return Status::kInvalidInput;
  }
  model_ = model;
  r_ = r_weight;
  a_pow_[0] = Mat4::Identity();
  for (int k = 1; k <= kN; ++k) a_pow_[static_cast<std::size_t>(k)] = a * a_pow_[static_cast<std::size_t>(k - 1)];
  for (int k = 0; k < kN; ++k) a_pow_b_[static_cast<std::size_t>(k)] = a_pow_[static_cast<std::size_t>(k)] * b;
  // X_{N+1} = A^N X_1 + sum_t A^{N-1-t} B U_t (t = 0..N-1 here).
  for (int t = 0; t < kN; ++t) b_stack_.block<4, 2>(0, 2 * t) = a_pow_b_[static_cast<std::size_t>(kN - 1 - t)];
  // Angle rows: theta_{j+1} = [A^{j+1} X_1]_theta + sum_{t<=j} [A^{j-t} B]_theta U_t.
  // Row 2j: theta_{j+1} + angle_max >= 0; row 2j+1: angle_max - theta_{j+1} >= 0.
  problem_.Clear(kFlywheelVariables, 0, kFlywheelAngleRows);
  for (int j = 0; j < kN; ++j) {
    for (int t = 0; t <= j; ++t) {
      const Mat<4, 2>& ab = a_pow_b_[static_cast<std::size_t>(j - t)];
      problem_.CI(2 * j, 2 * t) = ab(kTheta, 0);
      problem_.CI(2 * j, 2 * t + 1) = ab(kTheta, 1);
      problem_.CI(2 * j + 1, 2 * t) = -ab(kTheta, 0);
      problem_.CI(2 * j + 1, 2 * t + 1) = -ab(kTheta, 1);
    }
  }
  solver_.Reset();
  held_valid_ = false;
  ready_ = true;
  return Status::kOk;
}

Status FlywheelQp::SetTerminalHold(double relative_tolerance) {
  if (!std::isfinite(relative_tolerance) || relative_tolerance < 0.0) return Status::kInvalidInput;
  hold_tolerance_ = relative_tolerance;
  held_valid_ = false;
  return Status::kOk;
}

Status FlywheelQp::Solve(const FlywheelQpInput& in, FlywheelQpOutput& out) {
  const FlywheelLimits& lim = in.limits;
  // Safe output first: the reference control clamped into the limits.
  const bool limits_ok = std::isfinite(lim.cop_min_m) && std::isfinite(lim.cop_max_m) &&
                         lim.cop_min_m <= lim.cop_max_m && std::isfinite(lim.torque_max_Nm) &&
                         lim.torque_max_Nm >= 0.0 && std::isfinite(lim.angle_max_rad) &&
                         lim.angle_max_rad >= 0.0;
  out = FlywheelQpOutput{};
  if (limits_ok && in.u_ref[0].allFinite()) {
    out.u_now(0) = std::clamp(in.u_ref[0](0), lim.cop_min_m, lim.cop_max_m);
    out.u_now(1) = std::clamp(in.u_ref[0](1), -lim.torque_max_Nm, lim.torque_max_Nm);
  } else if (limits_ok) {
    out.u_now(0) = 0.5 * (lim.cop_min_m + lim.cop_max_m);
  }
  if (!ready_) return Status::kNotReady;
  bool finite = limits_ok && in.x1.allFinite() && in.x_terminal_ref.allFinite() &&
                in.v_terminal.allFinite();
  for (int t = 0; t < kN && finite; ++t) finite = in.u_ref[static_cast<std::size_t>(t)].allFinite();
  if (!finite) return Status::kInvalidInput;

  // Cost: 0.5 U'(B'VB + Rbar)U + U'(B'V e - Rbar U*),  e = A^N X_1 - X*.
  const Mat4 v_in = 0.5 * (in.v_terminal + in.v_terminal.transpose());
  const double v_in_norm = v_in.norm();
  double deviation = held_valid_ ? (v_in - v_held_).norm() : 0.0;
  // Hold when within tolerance (eps = 0: only a bitwise-equal V, whose G is unchanged anyway).
  const bool hold = held_valid_ && deviation <= hold_tolerance_ * v_in_norm;
  problem_.n = kFlywheelVariables;
  problem_.me = 0;
  problem_.mi = kFlywheelAngleRows;
  if (!hold) {
    deviation = 0.0;
    v_held_ = v_in;
    vb_held_ = v_held_ * b_stack_;
    // Lower triangle suffices for the solver; fill it, then the diagonal R below.
    for (int j = 0; j < kFlywheelVariables; ++j) {
      for (int i = j; i < kFlywheelVariables; ++i) problem_.G(i, j) = b_stack_.col(i).dot(vb_held_.col(j));
    }
    for (int t = 0; t < kN; ++t) {
      problem_.G(2 * t, 2 * t) += r_(0, 0);
      problem_.G(2 * t + 1, 2 * t + 1) += r_(1, 1);
      problem_.G(2 * t + 1, 2 * t) += r_(1, 0);
    }
    held_valid_ = true;
  }
  out.terminal_held = hold;
  out.terminal_deviation = v_in_norm > 0.0 ? deviation / v_in_norm : 0.0;
  const Vec4 e = a_pow_[kN] * in.x1 - in.x_terminal_ref;
  problem_.g = vb_held_.transpose() * e;
  for (int t = 0; t < kN; ++t) {
    const Vec2& us = in.u_ref[static_cast<std::size_t>(t)];
    const Vec2 r_us = r_ * us;
    problem_.g(2 * t) -= r_us(0);
    problem_.g(2 * t + 1) -= r_us(1);
    problem_.lower(2 * t) = lim.cop_min_m;
    problem_.upper(2 * t) = lim.cop_max_m;
    problem_.lower(2 * t + 1) = -lim.torque_max_Nm;
    problem_.upper(2 * t + 1) = lim.torque_max_Nm;
  }
  for (int j = 0; j < kN; ++j) {
    const double theta_free = a_pow_[static_cast<std::size_t>(j + 1)].row(kTheta).dot(in.x1);
    problem_.ci(2 * j) = theta_free + lim.angle_max_rad;
    problem_.ci(2 * j + 1) = lim.angle_max_rad - theta_free;
  }
  qp::Options options;
  options.warm_start = true;
  options.max_iterations = 4 * kFlywheelVariables;
  const Status st = solver_.Solve(problem_, options, &result_);
  out.qp_iterations = result_.iterations;
  if (st != Status::kOk) return st;
  for (int t = 0; t < kN; ++t) {
    out.u[static_cast<std::size_t>(t)] = result_.x.segment<2>(2 * t);
  }
  out.u_now = out.u[0];
  out.x_terminal = a_pow_[kN] * in.x1 + b_stack_ * result_.x;
  double max_angle = 0.0;
  for (int j = 0; j < kN; ++j) {
    const double theta = problem_.ci(2 * j) - lim.angle_max_rad +
                         problem_.CI.row(2 * j).dot(result_.x);
    max_angle = std::max(max_angle, std::fabs(theta));
  }
  out.max_abs_angle_rad = max_angle;
  return Status::kOk;
}

Status SampleFlywheelPlan(const planner::NominalPlan<planner::LipFlywheelModel>& plan,
                          double now_s, FlywheelQpInput& in) {
  if (!plan.valid) return Status::kNotReady;
  if (!std::isfinite(now_s)) return Status::kInvalidInput;
  planner::PlanSample<planner::LipFlywheelModel> s;
  for (int k = 0; k < kN; ++k) {
    const Status st = plan.Sample(now_s + plan.dt_s * k, s);
    if (st != Status::kOk) return st;
    in.u_ref[static_cast<std::size_t>(k)] = s.u;
  }
  const Status st = plan.Sample(now_s + plan.dt_s * kN, s);
  if (st != Status::kOk) return st;
  in.x_terminal_ref = s.x;
  in.v_terminal = s.vxx;
  return Status::kOk;
}

}  // namespace fw::middle
