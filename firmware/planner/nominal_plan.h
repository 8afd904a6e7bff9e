// nominal_plan.h: the planner's output buffer: nominal X/u, desired X*/u*, V0, V_x, V_xx and K.
#pragma once

#include <array>
#include <cmath>

#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/planner/plan_request.h"

namespace fw::planner {

// The plan's local models at one instant (thesis Eq. 2.2 and 2.3):
//   V(X) ~= v0 + vx'(X - x) + 0.5 (X - x)' vxx (X - x),   u(X) = u - k (X - x).
template <class Model>
struct PlanSample {
  typename Model::State x = Model::State::Zero();          // nominal state
  typename Model::Control u = Model::Control::Zero();      // nominal control (u0 of Eq. 2.3)
  typename Model::State x_des = Model::State::Zero();      // desired state X*
  typename Model::Control u_des = Model::Control::Zero();  // desired control u*
  double v0 = 0.0;                     // cost-to-go along the nominal from this instant
  typename Model::State vx = Model::State::Zero();         // dV/dX at the nominal
  typename Model::StateMat vxx = Model::StateMat::Zero();  // d2V/dX2 at the nominal
  typename Model::GainMat k = Model::GainMat::Zero();      // policy gain K
  bool clamped = false;          // the time was outside [t0, t_end] and was clamped
};

// Knot k sits at t0_s + k dt_s, k = 0..n_knots. Controls and gains of knot k hold over
// [t_k, t_k+1); knot n_knots holds the terminal LQR model (value P, gain K_lqr), which is the
// plan's answer for every time after its end. Everything is fixed-size: the buffer may live in
// static storage and be read by lower levels at any time between replans (double-buffer it
// when the planner runs in another thread).
template <class Model, int kCapacity = kMaxPlanKnots>
struct NominalPlan {
  using State = typename Model::State;
  using Control = typename Model::Control;
  using StateMat = typename Model::StateMat;
  using GainMat = typename Model::GainMat;
  static constexpr int kCap = kCapacity;

  bool valid = false;  // false until a solve succeeded (Sample then returns kNotReady)
  int n_knots = 0;     // number of control intervals N
  double t0_s = 0.0;
  double dt_s = 0.01;
  PlanRequest request;  // the footsteps and timing the plan was built from

  std::array<State, kCapacity + 1> x;
  std::array<Control, kCapacity + 1> u;
  std::array<State, kCapacity + 1> x_des;
  std::array<Control, kCapacity + 1> u_des;
  std::array<double, kCapacity + 1> v0;
  std::array<State, kCapacity + 1> vx;
  std::array<StateMat, kCapacity + 1> vxx;
  std::array<GainMat, kCapacity + 1> k;

  double EndTime() const { return t0_s + dt_s * n_knots; }

  // Samples the plan at time t_s: states and value terms are interpolated linearly between
  // knots, controls and gains are held (zero-order) over their interval. Times outside
  // [t0, end] are clamped (out.clamped). Returns kNotReady for an invalid plan, kInvalidInput
  // for a non-finite time (out untouched in both cases).
  Status Sample(double t_s, PlanSample<Model>& out) const {
    if (!valid || n_knots < 1) return Status::kNotReady;
    if (!std::isfinite(t_s)) return Status::kInvalidInput;
    const double s = (t_s - t0_s) / dt_s;
    out.clamped = s < 0.0 || s > static_cast<double>(n_knots);
    double sc = s < 0.0 ? 0.0 : s;
    if (sc > static_cast<double>(n_knots)) sc = static_cast<double>(n_knots);
    int i = static_cast<int>(std::floor(sc));
    if (i >= n_knots) i = n_knots;
    const int j = i < n_knots ? i + 1 : i;
    const double a = sc - static_cast<double>(i);
    out.x = x[i] + a * (x[j] - x[i]);
    out.x_des = x_des[i] + a * (x_des[j] - x_des[i]);
    out.v0 = v0[i] + a * (v0[j] - v0[i]);
    out.vx = vx[i] + a * (vx[j] - vx[i]);
    out.vxx = vxx[i] + a * (vxx[j] - vxx[i]);
    out.u = u[i];
    out.u_des = u_des[i];
    out.k = k[i];
    return Status::kOk;
  }

  // Policy of Eq. 2.3 at time t_s for the query state; kOk or Sample's statuses (u untouched).
  Status Policy(double t_s, const State& query, Control& u_out) const {
    PlanSample<Model> s;
    const Status st = Sample(t_s, s);
    if (st != Status::kOk) return st;
    if (!query.allFinite()) return Status::kInvalidInput;
    u_out = s.u - s.k * (query - s.x);
    return Status::kOk;
  }

  // Value function of Eq. 2.2 at time t_s for the query state.
  Status Value(double t_s, const State& query, double& v_out) const {
    PlanSample<Model> s;
    const Status st = Sample(t_s, s);
    if (st != Status::kOk) return st;
    if (!query.allFinite()) return Status::kInvalidInput;
    const State d = query - s.x;
    v_out = s.v0 + s.vx.dot(d) + 0.5 * d.dot(s.vxx * d);
    return Status::kOk;
  }
};

}  // namespace fw::planner
