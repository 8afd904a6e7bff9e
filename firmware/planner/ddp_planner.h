// ddp_planner.h: DDP trajectory optimisation of thesis Eq. 2.2-2.7 with LQR initialisation,
// regularisation and a line search, over a fixed-capacity NominalPlan (no heap).
#pragma once

#include <Eigen/Cholesky>
#include <array>
#include <cmath>

#include "hal/status.h"
#include "firmware/planner/dare.h"
#include "firmware/planner/ddp_config.h"
#include "firmware/planner/lip_flywheel_model.h"
#include "firmware/planner/lipm_model.h"
#include "firmware/planner/nominal_plan.h"
#include "firmware/planner/point_mass_model.h"
#include "firmware/planner/quadratic_cost.h"

namespace fw::planner {

// Usage: fill plan.n_knots, t0_s, dt_s, x_des[0..N], u_des[0..N] (BuildDesired does this from
// a footstep request), then Solve. The planner object holds the workspace (Jacobians and the
// candidate trajectory, about 0.5 MB for the point mass at 512 knots): keep it in static storage.
//
// Algorithm:
//  1. LQR at the last desired point (X*_N, u*_N) (thesis 2.2 "Initialization"): P seeds the
//     backward pass as the terminal value 0.5 (X_N - X*_N)' P (X_N - X*_N); the policy
//     u_t = u*_t - K_lqr (X_t - X*_t) rolls out the initial trajectory from X0.
//  2. Backward pass, Eq. 2.6 with the second-order dynamics terms V_x f_XX etc.; Q_uu is
//     regularised by mu I when needed, and V_x, V_xx use the forms that stay exact under
//     regularisation (they reduce to Eq. 2.6 at mu = 0).
//  3. Forward pass, Eq. 2.7 with step size alpha: u_new = u - alpha du - K (X_new - X).
//     Armijo backtracking on the actual versus predicted cost decrease.
//  4. Stop when the cost-to-go at X0 changes by less than the tolerance, then one more backward
//     pass so V_x, V_xx and K describe the returned nominal. Linear models (Model::kLinear)
//     converge in one full unregularised step (DDP is exact Newton for LQ problems); their value
//     gradient is then moved to the new nominal exactly, V_x += V_xx (X_new - X_old).
//
// Statuses: kOk; kIterationLimit (cap hit: the plan is still valid, the best trajectory found,
// with a consistent value function); kInvalidInput (non-finite or inconsistent inputs, dt of
// model and plan differ, bad knot count); the LQR's kNotPositiveDefinite / kNumericalFailure;
// kNumericalFailure (rollout left the model's admissible set, or regularisation exhausted).
// On every status other than kOk and kIterationLimit the plan is marked invalid.
template <class Model, int kCapacity = kMaxPlanKnots>
class DdpPlanner {
  static_assert(Model::kNu <= 4, "the backward pass inverts Q_uu in closed form (kNu <= 4)");

 public:
  using State = typename Model::State;
  using Control = typename Model::Control;
  using StateMat = typename Model::StateMat;
  using InputMat = typename Model::InputMat;
  using ControlMat = typename Model::ControlMat;
  using GainMat = typename Model::GainMat;
  using Plan = NominalPlan<Model, kCapacity>;
  using Cost = QuadraticCost<Model>;
  static constexpr int kNx = Model::kNx;
  static constexpr int kNu = Model::kNu;

  Status Solve(const Model& model, const Cost& cost, const DdpConfig& config, const State& x0,
               Plan& plan, DdpReport* report = nullptr);

  // Terminal LQR of the last solve (value matrix P and gain K_lqr).
  const StateMat& terminal_p() const { return p_terminal_; }
  const GainMat& terminal_k() const { return k_terminal_; }

  // Total cost of the plan's current trajectory (stage costs plus terminal LQR value).
  double TrajectoryCost(const Cost& cost, const Plan& plan) const;

 private:
  bool InputsValid(const Model& model, const Cost& cost, const DdpConfig& config,
                   const State& x0, const Plan& plan) const;
  void ComputeDerivatives(const Model& model, const Plan& plan);
  bool BackwardPass(const Model& model, const Cost& cost, double mu, Plan& plan);
  bool ForwardPass(const Model& model, const Cost& cost, const State& x0, double alpha,
                   const Plan& plan, double& cost_out);
  void FinishPlan(const Cost& cost, Plan& plan) const;

  std::array<StateMat, kCapacity> fx_;
  std::array<InputMat, kCapacity> fu_;
  std::array<Control, kCapacity> du_;
  std::array<State, kCapacity + 1> x_new_;
  std::array<Control, kCapacity + 1> u_new_;
  StateMat p_terminal_ = StateMat::Zero();
  GainMat k_terminal_ = GainMat::Zero();
  double predicted_linear_ = 0.0;     // sum Q_u' du
  double predicted_quadratic_ = 0.0;  // 0.5 sum du' Q_uu du
};

// ---------------------------------------------------------------------------------------------

// fx' V fx, fu' V fx, fu' V fu: the model's structured version when it has one, else dense.
template <class Model>
void ValueProductsOf(const Model& model, const typename Model::StateMat& fx,
                     const typename Model::InputMat& fu, const typename Model::StateMat& v,
                     typename Model::StateMat& fxt_v_fx, typename Model::GainMat& fut_v_fx,
                     typename Model::ControlMat& fut_v_fu) {
  if constexpr (requires { model.ValueProducts(fx, fu, v, fxt_v_fx, fut_v_fx, fut_v_fu); }) {
    model.ValueProducts(fx, fu, v, fxt_v_fx, fut_v_fx, fut_v_fu);
  } else {
    const typename Model::StateMat v_fx = v * fx;
    fxt_v_fx.noalias() = fx.transpose() * v_fx;
    fut_v_fx.noalias() = fu.transpose() * v_fx;
    fut_v_fu.noalias() = fu.transpose() * (v * fu);
  }
}

template <class Model, int kCapacity>
bool DdpPlanner<Model, kCapacity>::InputsValid(const Model& model, const Cost& cost,
                                               const DdpConfig& config, const State& x0,
                                               const Plan& plan) const {
  const int n = plan.n_knots;
  if (n < 1 || n > kCapacity) return false;
  if (!std::isfinite(plan.dt_s) || !(std::fabs(plan.dt_s - model.dt_s) <= 1e-12)) return false;
  if (!std::isfinite(plan.t0_s)) return false;
  if (!model.StateAdmissible(x0)) return false;
  if (!cost.q.allFinite() || !cost.r.allFinite()) return false;
  if (config.max_iterations < 1 || config.max_iterations > kMaxDdpIterations) return false;
  if (config.max_line_search_steps < 1 || config.max_line_search_steps > 60) return false;
  // mu_factor >= 2 bounds the regularisation loop: at most log2(mu_max / mu_min) increases.
  if (!(config.mu_factor >= 2.0) || !(config.mu_min > 0.0) || !(config.mu_max > config.mu_min) ||
      !(config.mu_max <= 1e20)) {
    return false;
  }
  for (int t = 0; t <= n; ++t) {
    if (!plan.x_des[t].allFinite() || !plan.u_des[t].allFinite()) return false;
  }
  return true;
}

template <class Model, int kCapacity>
void DdpPlanner<Model, kCapacity>::ComputeDerivatives(const Model& model, const Plan& plan) {
  const int n = Model::kLinear ? 1 : plan.n_knots;  // linear: one constant Jacobian pair
  for (int t = 0; t < n; ++t) model.Linearize(plan.x[t], plan.u[t], fx_[t], fu_[t]);
}

template <class Model, int kCapacity>
double DdpPlanner<Model, kCapacity>::TrajectoryCost(const Cost& cost, const Plan& plan) const {
  double total = 0.0;
  for (int t = 0; t < plan.n_knots; ++t) {
    total += cost.Stage(plan.x[t], plan.x_des[t], plan.u[t], plan.u_des[t]);
  }
  const State dn = plan.x[plan.n_knots] - plan.x_des[plan.n_knots];
  return total + 0.5 * dn.dot(p_terminal_ * dn);
}

template <class Model, int kCapacity>
bool DdpPlanner<Model, kCapacity>::BackwardPass(const Model& model, const Cost& cost, double mu,
                                                Plan& plan) {
  const int n = plan.n_knots;
  plan.vxx[n] = p_terminal_;
  plan.vx[n] = p_terminal_ * (plan.x[n] - plan.x_des[n]);
  State vx = plan.vx[n];
  StateMat vxx = p_terminal_;
  double lin = 0.0;
  double quad = 0.0;
  StateMat hxx;
  GainMat hux;
  ControlMat huu;
  for (int t = n - 1; t >= 0; --t) {
    const int d = Model::kLinear ? 0 : t;
    const StateMat& fx = fx_[d];
    const InputMat& fu = fu_[d];
    const State lx = cost.q * (plan.x[t] - plan.x_des[t]);
    const Control lu = cost.r * (plan.u[t] - plan.u_des[t]);
    const State qx = lx + fx.transpose() * vx;
    const Control qu = lu + fu.transpose() * vx;
    StateMat qxx;
    GainMat qux;
    ControlMat quu;
    ValueProductsOf(model, fx, fu, vxx, qxx, qux, quu);
    qxx += cost.q;
    quu += cost.r;
    if constexpr (!Model::kLinear) {
      model.ContractSecondOrder(plan.x[t], plan.u[t], vx, hxx, hux, huu);
      qxx += hxx;
      qux += hux;
      quu += huu;
    }
    ControlMat quu_reg = quu;
    quu_reg.diagonal().array() += mu;
    // Positive-definiteness test by Cholesky; the solve uses the closed-form inverse Eigen
    // provides for fixed sizes up to 4 (its general triangular solve is ~10x slower here).
    const Eigen::LLT<ControlMat> llt(quu_reg);
    if (llt.info() != Eigen::Success) return false;
    const ControlMat quu_inv = quu_reg.inverse();
    const GainMat k = quu_inv * qux;
    const Control du = quu_inv * qu;
    if (!k.allFinite() || !du.allFinite()) return false;
    const Control quu_du = quu * du;
    lin += qu.dot(du);
    quad += 0.5 * du.dot(quu_du);
    if (mu == 0.0) {
      // Eq. 2.6 as written: V_x = Q_x - K' Q_u, V_xx = Q_xx - Q_xu K.
      vx = qx - k.transpose() * qu;
      vxx = qxx - qux.transpose() * k;
    } else {
      // Exact under regularisation: the quadratic model evaluated at u = -du - K dx.
      vx = qx - k.transpose() * qu + k.transpose() * quu_du - qux.transpose() * du;
      const GainMat w = quu * k - qux;
      vxx = qxx + k.transpose() * w - qux.transpose() * k;
    }
    vxx = 0.5 * (vxx + vxx.transpose()).eval();
    plan.vx[t] = vx;
    plan.vxx[t] = vxx;
    plan.k[t] = k;
    du_[t] = du;
  }
  predicted_linear_ = lin;
  predicted_quadratic_ = quad;
  return vx.allFinite() && vxx.allFinite();
}

template <class Model, int kCapacity>
bool DdpPlanner<Model, kCapacity>::ForwardPass(const Model& model, const Cost& cost,
                                               const State& x0, double alpha, const Plan& plan,
                                               double& cost_out) {
  const int n = plan.n_knots;
  double total = 0.0;
  x_new_[0] = x0;
  for (int t = 0; t < n; ++t) {
    u_new_[t] = plan.u[t] - alpha * du_[t] - plan.k[t] * (x_new_[t] - plan.x[t]);
    total += cost.Stage(x_new_[t], plan.x_des[t], u_new_[t], plan.u_des[t]);
    x_new_[t + 1] = model.Step(x_new_[t], u_new_[t]);
    if (!model.StateAdmissible(x_new_[t + 1])) return false;
  }
  const State dn = x_new_[n] - plan.x_des[n];
  total += 0.5 * dn.dot(p_terminal_ * dn);
  cost_out = total;
  return std::isfinite(total);
}

template <class Model, int kCapacity>
void DdpPlanner<Model, kCapacity>::FinishPlan(const Cost& cost, Plan& plan) const {
  const int n = plan.n_knots;
  const State dn = plan.x[n] - plan.x_des[n];
  plan.v0[n] = 0.5 * dn.dot(p_terminal_ * dn);
  for (int t = n - 1; t >= 0; --t) {
    plan.v0[t] = plan.v0[t + 1] + cost.Stage(plan.x[t], plan.x_des[t], plan.u[t], plan.u_des[t]);
  }
  plan.k[n] = k_terminal_;
  plan.u[n] = plan.u_des[n] - k_terminal_ * dn;
  plan.valid = true;
}

template <class Model, int kCapacity>
Status DdpPlanner<Model, kCapacity>::Solve(const Model& model, const Cost& cost,
                                           const DdpConfig& config, const State& x0, Plan& plan,
                                           DdpReport* report) {
  DdpReport local;
  DdpReport& rep = report != nullptr ? *report : local;
  rep = DdpReport{};
  plan.valid = false;
  if (!InputsValid(model, cost, config, x0, plan)) {
    rep.status = Status::kInvalidInput;
    return rep.status;
  }
  const int n = plan.n_knots;

  // 1. Terminal LQR at the last desired point, and the LQR-policy rollout.
  StateMat fx_end;
  InputMat fu_end;
  model.Linearize(plan.x_des[n], plan.u_des[n], fx_end, fu_end);
  rep.lqr_status = SolveDare<kNx, kNu>(fx_end, fu_end, cost.q, cost.r, p_terminal_, k_terminal_);
  if (rep.lqr_status != Status::kOk) {
    rep.status = rep.lqr_status == Status::kIterationLimit ? Status::kNumericalFailure
                                                            : rep.lqr_status;
    return rep.status;
  }
  plan.x[0] = x0;
  for (int t = 0; t < n; ++t) {
    plan.u[t] = plan.u_des[t] - k_terminal_ * (plan.x[t] - plan.x_des[t]);
    plan.x[t + 1] = model.Step(plan.x[t], plan.u[t]);
    if (!model.StateAdmissible(plan.x[t + 1])) {
      rep.status = Status::kNumericalFailure;
      return rep.status;
    }
  }
  double cost_now = TrajectoryCost(cost, plan);
  rep.cost_history[0] = cost_now;
  rep.history_size = 1;

  // 2-4. DDP iterations.
  if constexpr (Model::kLinear) ComputeDerivatives(model, plan);
  double mu = 0.0;
  bool converged = false;
  bool value_consistent = false;
  Status status = Status::kIterationLimit;
  for (int it = 0; it <= config.max_iterations; ++it) {
    if constexpr (!Model::kLinear) ComputeDerivatives(model, plan);
    bool backward_ok = BackwardPass(model, cost, mu, plan);
    while (!backward_ok) {
      mu = mu < config.mu_min ? config.mu_min : mu * config.mu_factor;
      ++rep.regularisation_increases;
      if (mu > config.mu_max) break;
      backward_ok = BackwardPass(model, cost, mu, plan);
    }
    if (!backward_ok) {
      status = Status::kNumericalFailure;
      break;
    }
    value_consistent = true;
    const double tol = config.abs_tolerance + config.rel_tolerance * std::fabs(cost_now);
    if (converged || predicted_linear_ <= tol) {
      converged = true;
      break;
    }
    if (it == config.max_iterations) break;  // cap reached; value function is consistent

    // Line search on the forward pass.
    ++rep.iterations;
    double alpha = 1.0;
    bool accepted = false;
    double cost_new = cost_now;
    for (int ls = 0; ls < config.max_line_search_steps; ++ls) {
      const double predicted = alpha * predicted_linear_ - alpha * alpha * predicted_quadratic_;
      if (ForwardPass(model, cost, x0, alpha, plan, cost_new) && cost_new <= cost_now &&
          cost_now - cost_new >= config.armijo_fraction * predicted) {
        accepted = true;
        break;
      }
      alpha *= 0.5;
    }
    if (!accepted) {
      ++rep.rejected_line_searches;
      mu = mu < config.mu_min ? config.mu_min : mu * config.mu_factor;
      ++rep.regularisation_increases;
      if (mu > config.mu_max) {
        status = Status::kNumericalFailure;
        break;
      }
      continue;
    }
    const double decrease = cost_now - cost_new;
    const bool exact_newton = Model::kLinear && mu == 0.0 && alpha == 1.0;
    if (exact_newton) {
      // LQ problem: the backward pass holds the exact quadratic value function; move its
      // gradient to the new nominal (V_x(X_new) = V_x(X_old) + V_xx (X_new - X_old)).
      for (int t = 0; t <= n; ++t) plan.vx[t] += plan.vxx[t] * (x_new_[t] - plan.x[t]);
    }
    for (int t = 0; t <= n; ++t) plan.x[t] = x_new_[t];
    for (int t = 0; t < n; ++t) plan.u[t] = u_new_[t];
    cost_now = cost_new;
    rep.cost_history[static_cast<std::size_t>(rep.history_size++)] = cost_now;
    value_consistent = exact_newton;
    if (exact_newton) {
      converged = true;
      break;
    }
    mu = mu / config.mu_factor;
    if (mu < config.mu_min) mu = 0.0;
    if (decrease <= config.abs_tolerance + config.rel_tolerance * std::fabs(cost_now)) {
      converged = true;  // the next loop pass recomputes the value function and stops
    }
  }
  rep.final_mu = mu;
  if (converged) status = Status::kOk;
  if (status == Status::kNumericalFailure || !value_consistent) {
    rep.status = Status::kNumericalFailure;
    return rep.status;
  }
  FinishPlan(cost, plan);
  rep.status = status;
  return status;
}

extern template class DdpPlanner<PointMassModel>;
extern template class DdpPlanner<LipmModel>;
extern template class DdpPlanner<LipFlywheelModel>;

}  // namespace fw::planner
