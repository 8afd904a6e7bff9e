// inverse_kinematics.h: the velocity-level QP inverse kinematics of thesis 3.6 (Eq. 3.33-3.42).
//
//   static fw::ik::InverseKinematicsQp ik;     // static storage only (~0.2 MB)
//   fw::ik::IkParams params;  MakeDefaultIkParams(&params);  ik.Configure(params);
//   ik.Reset(q_measured);                      // IK state q_ik = q, qd_ik = 0, anchors at the soles
//   every tick: ik.Step(targets, contacts, &out);   // out.q, out.v: the desired full state
//
// The IK keeps its own state (q_ik, qd_ik) and integrates it every tick (3.6: "configuration is
// numerically integrated from the optimized velocity"). Each Step solves for X = qd_ik:
//   costs (Eq. 3.7 blocks): contact anchors (Eq. 3.37-3.38 with x_anchor*, xd* = 0, w_footd),
//     hands (palm pose), CoM (horizontal; height optional), pelvis and torso orientation,
//     joint tracking / regularisation (Eq. 3.39, zero on the floating base), change in velocity
//     (Eq. 3.40), an identity floor;
//   bounds: joint position limits (Eq. 3.41) intersected with joint velocity limits;
//   inequalities: the self-collision velocity damper per checked capsule pair within the
//     influence distance (Eq. 3.34-3.36), Cartesian frame position limits and the CoM support
//     box around the anchors (Eq. 3.42);
// then q_ik <- q_ik (+) qd_ik dt (model::Integrate) and the kinematics at the new q_ik (poses,
// velocities J qd_ik, CoM, capsule pair distances) are what ID tracks (Eq. 4.4-4.5). The
// anchors follow the measured soles by Eq. 3.33 every tick.
//
// Failure: non-finite targets or measurements (kInvalidInput), any QP status other than kOk,
// or a non-finite solution: qd_ik = 0 and q_ik is held (the safe output: the desired state
// stops where it is), the status is returned and counted. Never allocates, never throws; the QP
// is bounded by IkParams::max_qp_iterations.
#pragma once

#include <array>
#include <cstdint>

#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/ik/capsule_geometry.h"
#include "firmware/ik/ik_params.h"
#include "firmware/ik/ik_sizes.h"
#include "firmware/ik/ik_targets.h"
#include "firmware/model/robot.h"

namespace fw::ik {

// The IK's desired full state and its kinematics, after the tick's integration.
struct IkOutput {
  Status status = Status::kNotReady;
  bool used_fallback = true;            // qd_ik = 0 this tick (status not kOk)
  ConfigVec q = ConfigVec::Zero();      // q_ik (model convention)
  TangentVec v = TangentVec::Zero();    // qd_ik
  Vec3 com_pos_m = Vec3::Zero();        // CoM of q_ik, world
  Vec3 com_vel_mps = Vec3::Zero();      // J_com qd_ik
  std::array<Vec3, 2> hand_pos_m{{Vec3::Zero(), Vec3::Zero()}};  // palm origins, world
  std::array<Mat3, 2> hand_rot{{Mat3::Identity(), Mat3::Identity()}};
  std::array<Vec6, 2> hand_vel{{Vec6::Zero(), Vec6::Zero()}};     // [linear; angular], world
  Mat3 pelvis_rot = Mat3::Identity();
  Vec3 pelvis_angvel_radps = Vec3::Zero();
  Mat3 torso_rot = Mat3::Identity();
  Vec3 torso_angvel_radps = Vec3::Zero();
  std::array<Vec3, 2> anchor_pos_m{{Vec3::Zero(), Vec3::Zero()}};  // contact anchors (Eq. 3.33)
  std::array<Mat3, 2> anchor_rot{{Mat3::Identity(), Mat3::Identity()}};
  double min_pair_distance_m = kInfinity;  // smallest checked capsule pair distance at q_ik
  int min_pair = -1;                       // its index in IkParams::collision_pairs
  int collision_rows = 0;                  // witness rows within the influence distance this tick
  int active_collision_rows = 0;           // of those, active at the QP optimum
  int active_joint_bounds = 0;             // joint position/velocity bounds active at the optimum
  int qp_iterations = 0;
  int consecutive_failures = 0;
  std::uint64_t total_failures = 0;
};

class InverseKinematicsQp {
 public:
  InverseKinematicsQp();

  // kOk, or kInvalidInput (ValidateIkParams); unconfigured afterwards on error.
  Status Configure(const IkParams& params);
  const IkParams& params() const { return params_; }

  // Starts the IK state at q (joints clamped into their limits), qd_ik = 0, the anchors at the
  // soles of q, the Eq. 3.40 reference zero. kNotReady (unconfigured), kInvalidInput (non-finite
  // q or a bad quaternion: the state is unchanged).
  Status Reset(const ConfigVec& q);
  bool started() const { return started_; }

  // One tick: Eq. 3.33 anchor update, Assemble, SolveAssembled, Advance. Returns out->status.
  Status Step(const IkTargets& targets, const IkContactMeasurement& contacts, IkOutput* out);

  // The parts of Step (benchmarks time them apart; Step is the three in order).
  void AdaptAnchors(const IkContactMeasurement& contacts);
  Status Assemble(const IkTargets& targets);
  Status SolveAssembled();
  void Advance(IkOutput* out);

  // The output of the current state without a tick (e.g. right after Reset).
  void Describe(IkOutput* out) const { WriteOutput(out); }

  // The last assembled QP, its cost terms and result (tests check them against an oracle).
  const IkProblem& problem() const { return problem_; }
  const IkCost& cost() const { return cost_; }
  const IkResult& result() const { return result_; }
  // Kinematics at the current q_ik.
  const RobotDynamics& dynamics() const { return dyn_; }
  const ConfigVec& q() const { return q_; }
  const TangentVec& v() const { return v_; }
  // Signed distance of checked pair i at the current q_ik (m), and its geometry.
  const PairGeometry& pair_geometry(int i) const { return pair_geom_[static_cast<std::size_t>(i)]; }

 private:
  void ComputeKinematicsAtState();
  const Mat<6, kNv>& BodyJacobian(int body);
  Status AddCosts(const IkTargets&
                      t);  // the first failed term: kInvalidInput (non-finite) or kCapacityExceeded
  void AddBounds();
  void AddCollisionRows();
  void AddCartesianLimitRows();
  void AddComLimitRows();
  void WriteOutput(IkOutput* out) const;

  IkParams params_;
  bool configured_ = false;
  bool started_ = false;
  bool assembled_ok_ = false;
  Status assemble_status_ = Status::kNotReady;
  Status solve_status_ = Status::kNotReady;

  ConfigVec q_ = ConfigVec::Zero();
  TangentVec v_ = TangentVec::Zero();
  TangentVec v_prev_ = TangentVec::Zero();
  std::array<Vec3, 2> anchor_pos_{{Vec3::Zero(), Vec3::Zero()}};
  std::array<Mat3, 2> anchor_rot_{{Mat3::Identity(), Mat3::Identity()}};

  RobotDynamics dyn_;  // kinematics (stage 1) and CMM (stage 2) at q_
  std::array<PairGeometry, kMaxCollisionPairs> pair_geom_{};
  std::array<PairGeometry, kMaxCollisionPairs> pair_geom2_{};  // second witnesses
  std::array<bool, kMaxCollisionPairs> has_second_{};
  double min_pair_distance_ = kInfinity;
  int min_pair_ = -1;
  int collision_rows_ = 0;
  std::array<Mat<6, kNv>, RobotModel::kNumBodies> body_jac_{};
  std::array<bool, RobotModel::kNumBodies> body_jac_valid_{};
  Mat<6, kNv> jac_;    // scratch frame Jacobian
  Mat<3, kNv> jcom_;

  std::uint64_t total_failures_ = 0;
  int consecutive_failures_ = 0;

  IkCost cost_;
  IkProblem problem_;
  IkSolver solver_;
  IkResult result_;
  qp::Options options_;
};

}  // namespace fw::ik
