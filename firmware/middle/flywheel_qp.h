// flywheel_qp.h: the angular momentum controller of thesis 5.3.1 (Eq. 5.5-5.8): a receding-
// horizon QP over N = 60 LIPFM controls with the DDP value function as terminal cost, CoP and
// flywheel torque bounds, and flywheel angle limits at every step.
#pragma once

#include <array>

#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/planner/lip_flywheel_model.h"
#include "firmware/planner/nominal_plan.h"
#include "firmware/qp/qp_problem.h"
#include "firmware/qp/qp_result.h"
#include "firmware/qp/qp_solver.h"

namespace fw::middle {

inline constexpr int kFlywheelHorizon = 60;                    // N, thesis 5.3.2
inline constexpr int kFlywheelVariables = 2 * kFlywheelHorizon;  // U = (p_1, tau_1, ..., tau_N)
inline constexpr int kFlywheelAngleRows = 2 * kFlywheelHorizon;  // theta_min/max, steps 2..N+1

struct FlywheelLimits {
  double cop_min_m = -0.04;     // support polygon along the plane's axis, world [m]
  double cop_max_m = 0.04;
  double torque_max_Nm = 100.0;  // |tau| bound ("some arbitrary torque limits", 5.3.1)
  double angle_max_rad = 0.5;    // |theta| bound (the practical addition 5.3.1 asks for)
};

struct FlywheelQpInput {
  Vec4 x1 = Vec4::Zero();  // current state (x, theta, xd, thetad)
  std::array<Vec2, kFlywheelHorizon> u_ref{};  // U*_t: nominal (p, tau) over the horizon
  Vec4 x_terminal_ref = Vec4::Zero();          // X*_{N+1}: nominal state N steps ahead
  Mat4 v_terminal = Mat4::Identity();          // V_{N+1}: DDP value Hessian there
  FlywheelLimits limits{};
};

struct FlywheelQpOutput {
  Vec2 u_now = Vec2::Zero();  // U_1 = (p, tau) to apply now
  std::array<Vec2, kFlywheelHorizon> u{};  // the whole optimised sequence
  Vec4 x_terminal = Vec4::Zero();          // predicted X_{N+1}
  double max_abs_angle_rad = 0.0;          // over the predicted steps 2..N+1
  int qp_iterations = 0;
  bool terminal_held = false;       // the QP used the held V, not in.v_terminal (see SetTerminalHold)
  double terminal_deviation = 0.0;  // |V_in - V_used|_F / |V_in|_F of this solve [-]
};

// Cost (Eq. 5.7, 5.8 with w_state = w_reg = 1, as 0.5 |A U - b|^2 of Eq. 3.7):
//   (X_{N+1} - X*)' V (X_{N+1} - X*) + sum_t (U_t - U*_t)' R (U_t - U*_t),
//   X_{N+1} = A^N X_1 + [A^{N-1} B ... B] U  (Eq. 5.6),  R the model cost's control weight.
// Constraints: cop_min <= p_t <= cop_max and |tau_t| <= torque_max (bounds), and
// |theta_{t+1}| <= angle_max for t = 1..N (120 rows, theta is linear in the taus).
// Usage: SetModel once (precomputes A^k, A^k B and the angle rows), then Solve every tick.
// Terminal hold (SetTerminalHold, default 0 = exact): the Hessian G depends only on V, so when
// V changes every tick (a walking plan) G must be refactorised (about 10x slower than a hot
// start). With a tolerance eps > 0 the QP keeps the V of an earlier solve while
// |V_in - V_held|_F <= eps |V_in|_F, and otherwise takes V_in and holds that. The solved problem
// is then exactly the QP with V_held (G bitwise unchanged, the solver hot-starts); its answer
// is suboptimal for V_in by at most |V_in - V_held|_2 (|e_held|^2 + |e_opt|^2), e the terminal
// errors of the two answers (tested).
// Statuses: kOk; kNotReady (no model); kInvalidInput (non-finite input, reversed limits, the
// current angle outside the limits is allowed but then the rows start infeasible ->
// kInfeasible from the QP); the QP's statuses. Safe output: the CoP clamped reference control
// u_ref[0] (p clamped to the polygon, tau clamped to the limit).
class FlywheelQp {
 public:
  using ProblemType = qp::Problem<kFlywheelVariables, 0, kFlywheelAngleRows>;
  using SolverType = qp::Solver<kFlywheelVariables, 0, kFlywheelAngleRows>;
  using ResultType = qp::Result<kFlywheelVariables, 0, kFlywheelAngleRows>;

  Status SetModel(const planner::LipFlywheelModel& model, const Mat2& r_weight);
  // Relative Frobenius tolerance eps >= 0 of the terminal hold (above); kInvalidInput for a
  // negative or non-finite eps (the setting is unchanged). Drops the held V.
  Status SetTerminalHold(double relative_tolerance);
  Status Solve(const FlywheelQpInput& in, FlywheelQpOutput& out);
  const ResultType& last_result() const { return result_; }
  const ProblemType& last_problem() const { return problem_; }  // diagnostics and tests
  const Mat4& held_terminal() const { return v_held_; }  // the V of the last assembled G

 private:
  bool ready_ = false;
  bool held_valid_ = false;     // problem_.G (lower triangle) was assembled from v_held_
  double hold_tolerance_ = 0.0;
  Mat4 v_held_ = Mat4::Zero();  // symmetrised V that G was built from
  Mat<4, kFlywheelVariables> vb_held_ = Mat<4, kFlywheelVariables>::Zero();  // v_held_ B
  planner::LipFlywheelModel model_{};
  Mat2 r_ = Mat2::Identity();
  std::array<Mat4, kFlywheelHorizon + 1> a_pow_{};       // A^k, k = 0..N
  std::array<Mat<4, 2>, kFlywheelHorizon> a_pow_b_{};    // A^k B, k = 0..N-1
  Mat<4, kFlywheelVariables> b_stack_ = Mat<4, kFlywheelVariables>::Zero();  // calligraphic B
  ProblemType problem_;
  SolverType solver_;
  ResultType result_;
};

// Fills in.u_ref, x_terminal_ref and v_terminal from a flywheel plan at time now_s: u_ref[k] is
// the nominal control at now + k dt, the terminal sample is at now + N dt (past the plan's end
// the terminal LQR model, which is the thesis' fixed-point case). kOk or the plan's statuses.
Status SampleFlywheelPlan(const planner::NominalPlan<planner::LipFlywheelModel>& plan,
                          double now_s, FlywheelQpInput& in);

}  // namespace fw::middle
