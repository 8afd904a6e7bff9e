// inverse_dynamics.h: the whole-body QP inverse dynamics of thesis 3.5 (Eq. 3.14-3.32).
//
//   static fw::wbc::InverseDynamicsQp id;     // ~0.3 MB: static storage only
//   fw::wbc::IdParams params;  MakeDefaultIdParams(&params);  id.Configure(params);
//   dyn.Update(q, v);                          // the caller owns the model update
//   id.Solve(dyn, q, v, targets, &out);        // every tick: out.tau_Nm, out.qdd, out.wrench_world
//
// Unknowns X = [qdd; lambda], lambda = [F_l; M_l; F_r; M_r] the sole wrenches in world axes at
// the sole origins. Torques are eliminated with Eq. 3.15, tau = M_l qdd + h'_l - J_l' lambda,
// and recovered from X after the solve. Equalities: the six floating-base rows (Eq. 3.16).
// Inequalities per sole: friction pyramid (Eq. 3.30), CoP inside the sole rectangle (Eq. 3.31),
// Fz >= 0 (Eq. 3.32), Fz <= s Fz_max with s the blended support factor (3.5.1); joint torque
// limits (Eq. 3.15). Costs: the named terms of id_terms.h, each one weighted block (Eq. 3.7).
//
// Structural-change smoothing (3.5.1): both soles are always in the QP. Each has a support
// factor s in [0, 1] low-pass filtered towards 1 (planned contact) or 0 (not). s scales the Fz
// cap, the stance weight of its acceleration term (w_footdd (1 + 99 s), target (1 - s) x
// swing PD), the CoP term and the vertical-force target; the contact blend term, weight
// (1 - s) w_unloaded, pulls its wrench towards s lambda_ref (the wrench it had when the plan
// released it, or its weight share when the plan loads it). So a contact change moves every
// hard and soft constraint, and the wrench itself, continuously (about 3 % per tick at the
// default 30 ms time constant).
//
// Failure: on any QP status other than kOk the previous good torques and wrenches are output
// (out.used_fallback), qdd = 0, and the failure is counted; the caller decides when to leave
// (the Controller goes to hold posture after a few ticks). Never allocates, never throws; the
// QP is bounded by IdParams::max_qp_iterations.
#pragma once

#include <array>
#include <cstdint>

#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/model/robot.h"
#include "firmware/wbc/id_params.h"
#include "firmware/wbc/id_sizes.h"
#include "firmware/wbc/id_targets.h"
#include "firmware/wbc/id_terms.h"

namespace fw::wbc {

struct IdOutput {
  Status status = Status::kNotReady;  // status of this tick's QP (or kInvalidInput / kNotReady)
  bool used_fallback = true;          // tau, wrench are the last good ones (status not kOk)
  TangentVec qdd = TangentVec::Zero();       // generalised acceleration (model convention)
  WrenchVec wrench_world = WrenchVec::Zero();  // lambda: [F; M] per sole, world axes, sole origin
  JointVec tau_Nm = JointVec::Zero();        // joint torques, Eq. 3.15
  std::array<Vec6, kNumContacts> wrench_sole{{Vec6::Zero(), Vec6::Zero()}};  // the same wrenches in the sole frames
  std::array<Vec2, kNumContacts> cop_sole_m{{Vec2::Zero(), Vec2::Zero()}};   // CoP of each sole in its frame (0 when Fz ~ 0)
  std::array<double, kNumContacts> support{};    // blended support factors s (3.5.1)
  int qp_iterations = 0;
  double objective = 0.0;
  int consecutive_failures = 0;       // ticks in a row whose QP did not return kOk
  std::uint64_t total_failures = 0;   // since Configure
};

class InverseDynamicsQp {
 public:
  InverseDynamicsQp();

  // kOk, or kInvalidInput (ValidateIdParams); unconfigured afterwards on error.
  Status Configure(const IdParams& params);
  const IdParams& params() const { return params_; }
  // Mutable weights and gains for behaviours and tests (validated at the next Solve).
  IdWeights& weights() { return params_.weights; }
  IdGains& gains() { return params_.gains; }

  // Forgets the previous solution (Eq. 3.28 references become zero) and the support factors
  // (the next Solve starts them at the planned contacts without blending).
  void Reset();
  // Sets the references of Eq. 3.28 (previous torques and wrenches) and the support factors,
  // e.g. from measured torques and foot forces when another controller hands over.
  void Seed(const JointVec& tau_prev_Nm, const WrenchVec& wrench_prev, const std::array<double, kNumContacts>& support);

  // One tick: Assemble + SolveAssembled. dyn must have been Update()d at (q, v).
  Status Solve(const RobotDynamics& dyn, const ConfigVec& q, const TangentVec& v, const IdTargets& targets,
               IdOutput* out);

  // The two halves of Solve (benchmarks time them apart). Assemble advances the support
  // factors, builds the cost and the constraints; kOk, kNotReady (unconfigured), kInvalidInput
  // (non-finite state or targets, invalid parameters); on error SolveAssembled outputs the
  // fallback without solving.
  Status Assemble(const RobotDynamics& dyn, const ConfigVec& q, const TangentVec& v, const IdTargets& targets);
  Status SolveAssembled(IdOutput* out);

  // The last assembled QP as solved, in scaled variables x~ = D^-1 X (D = 1 on qdd,
  // wrench_scale() on lambda; tests check solutions against these rows), and its cost terms
  // (in X, before scaling).
  const IdProblem& problem() const { return problem_; }
  static double wrench_scale() ;
  const IdCost& cost() const { return cost_; }
  const IdResult& result() const { return result_; }
  // Torque map of Eq. 3.15 at the last assembly: tau = torque_map() X + torque_offset().
  const Mat<kNumJoints, kNumVariables>& torque_map() const { return T_; }
  const JointVec& torque_offset() const { return t0_; }
  const std::array<double, kNumContacts>& support() const { return support_; }
  // Weight of each term in the last assembly (0: not in the QP).
  double term_weight(IdTerm t) const { return term_weight_[static_cast<std::size_t>(t)]; }

 private:
  void UpdateSupport(const IdTargets& targets);
  void ComputeWeightShares(const IdTargets& targets, std::array<double, kNumContacts>* share) const;
  void AddCosts(const RobotDynamics& dyn, const ConfigVec& q, const TangentVec& v, const IdTargets& targets);
  void AddConstraints(const RobotDynamics& dyn);
  void ScaleProblem();
  template <typename DA, typename DB>
  void AddTerm(IdTerm term, double weight, const Eigen::MatrixBase<DA>& a, const Eigen::MatrixBase<DB>& b, int col);
  template <typename DB>
  void AddIdentityTerm(IdTerm term, double weight, const Eigen::MatrixBase<DB>& target, int col);
  void Fallback(Status status, IdOutput* out);

  IdParams params_;
  bool configured_ = false;
  bool assembled_ok_ = false;
  Status assemble_status_ = Status::kNotReady;

  // Per-tick model terms.
  Mat<kNumWrench, kNv> Jc_;                 // stacked sole Jacobians (world axes)
  WrenchVec jdv_c_;                         // stacked Jdot v
  std::array<Mat3, kNumContacts> rot_c_{{Mat3::Identity(), Mat3::Identity()}};  // sole axes in the world
  std::array<Vec3, kNumContacts> pos_c_{{Vec3::Zero(), Vec3::Zero()}};
  std::array<Vec6, kNumContacts> vel_c_{{Vec6::Zero(), Vec6::Zero()}};
  TangentVec h_mod_;                        // h' = h - J_com' F_err (Eq. 3.45) + h_offset (Eq. 6.4)
  Mat<kNumJoints, kNumVariables> T_;        // Eq. 3.15: tau = T X + t0
  JointVec t0_;
  Mat<3, kNv> jcom_;
  Mat<6, kNv> jframe_;
  Mat<6, kNv> a6_;                          // scratch for 6-row terms
  Mat<3, kNumWrench> a_wrench_;             // scratch for wrench-row terms

  // Structural smoothing and Eq. 3.28 references.
  std::array<double, kNumContacts> support_{};
  bool support_init_ = false;
  std::array<bool, kNumContacts> plan_prev_{};      // last tick's in_contact
  std::array<Vec6, kNumContacts> wrench_release_{{Vec6::Zero(), Vec6::Zero()}}; // wrench when the plan released the contact
  JointVec tau_prev_;
  WrenchVec wrench_prev_;
  std::uint64_t total_failures_ = 0;
  int consecutive_failures_ = 0;
  std::array<double, kNumIdTerms> term_weight_{};

  IdCost cost_;
  IdProblem problem_;
  IdSolver solver_;
  IdResult result_;
  qp::Options options_;
};

}  // namespace fw::wbc
