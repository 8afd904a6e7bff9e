// dynamics.h: fixed-size floating-base kinematics and dynamics over a generated robot model type.
//
//   static fw::model::Dynamics<fw::RobotModel> dyn;   // the workspace: static storage, no heap
//   dyn.Update(q, v);                                 // kinematics, M, CMM, h, bias terms
//   dyn.M(); dyn.h(); dyn.Cmm(); dyn.CmmDotV(); dyn.CoM();
//   dyn.FrameJacobian(frame, &J); dyn.FrameJdotV(frame, &jdot_v);
//
// The model (a `struct Model` from tools/model_gen, e.g. fw::RobotModel) is immutable
// compile-time data; this class is the workspace. Conventions (q, v, Jacobians, CMM) are written
// at the top of every generated model header.
//
// Algorithms (Featherstone, "Rigid Body Dynamics Algorithms", 2008; thesis Eq. 3.8-3.17): every
// body quantity is kept in ONE frame, world axes with the origin at the current base origin, so
// motion subspaces S_i are plain 6-vectors and no body-to-body transforms are needed:
//   velocities  V_i = V_parent + S_i qd_i,  bias accelerations A_i = A_parent + V_i x S_i qd_i;
//   RNEA        F_i = I_i (A_i - a_gravity) + V_i x* I_i V_i, summed towards the root, tau_i = S_i.F_i;
//   CRBA        M_ij = S_i . (Ic_j S_j) for i an ancestor of j (Ic: composite inertia);
//   CMM         column j = Ic_j S_j moved to the CoM (thesis Eq. 3.9-3.13 computed in tree form);
//   Cdot v      the root's total force at a = 0 without gravity, moved to the CoM.
// Cost is linear in bodies except M (ancestors of each joint). No dense 6N stacks are formed.
#pragma once

#include <array>
#include <cmath>

#include "firmware/robot/robot_constants.h"
#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/model/configuration.h"
#include "firmware/model/model_types.h"
#include "firmware/model/spatial.h"

namespace fw::model {

template <class ModelT>
class Dynamics {
 public:
  using Model = ModelT;
  static constexpr int kNq = Model::kNq;
  static constexpr int kNv = Model::kNv;
  static constexpr int kNumJoints = Model::kNumJoints;
  static constexpr int kNumBodies = Model::kNumBodies;
  static constexpr int kNumFrames = Model::kNumFrames;

  using ConfigVector = Vec<kNq>;
  using TangentVector = Vec<kNv>;
  using MassMatrix = Mat<kNv, kNv>;
  using Jacobian = Mat<6, kNv>;
  using CentroidalMatrix = Mat<6, kNv>;
  using ComJacobian = Mat<3, kNv>;

  // Largest accepted deviation of |quaternion| from 1 (it is normalised internally).
  static constexpr double kQuaternionNormTolerance = 1e-3;

  // Starts at the neutral configuration with zero velocity; every output is valid.
  Dynamics();

  // World gravity, m/s^2 (default (0, 0, -9.81)). Enters h, InverseDynamics and PotentialEnergy
  // (at the next ComputeVelocityTerms); CmmDotV and FrameJdotV never include gravity.
  void SetGravity(const Vec3& gravity_mps2) { gravity_ = gravity_mps2; }
  const Vec3& gravity() const { return gravity_; }

  // Stage 1: body poses, joint motion subspaces, world inertias, composite inertias, CoM.
  // kInvalidInput for non-finite q or |quaternion - 1| > kQuaternionNormTolerance: the workspace
  // then holds the neutral configuration. The quaternion is normalised.
  Status ComputeKinematics(const ConfigVector& q);
  // Stage 2 (after stage 1): mass matrix M (CRBA), centroidal momentum matrix C, CoM Jacobian.
  void ComputeMassMatrix() { CompositeColumns<true>(); }
  // Stage 2 without M, for callers that need only C and the CoM Jacobian.
  void ComputeCentroidalMatrix() { CompositeColumns<false>(); }
  // Stage 3 (after stage 1): body velocities and bias accelerations, h(q, v) (RNEA with a = 0,
  // gravity included), Cdot_v, centroidal momentum, energies. kInvalidInput for non-finite v:
  // the velocity terms are then those of v = 0.
  Status ComputeVelocityTerms(const TangentVector& v);
  // All three stages (what the whole-body controller needs every tick).
  Status Update(const ConfigVector& q, const TangentVector& v);

  // RNEA: tau = M(q) a + h(q, v). Runs stages 1 and 3 for (q, v), so the workspace afterwards
  // describes (q, v) (M is not recomputed). kInvalidInput for non-finite input (tau = 0).
  Status InverseDynamics(const ConfigVector& q, const TangentVector& v, const TangentVector& a,
                         TangentVector* tau);
  // out = M a without forming M (after stage 1). kInvalidInput for non-finite a (out = 0).
  Status MassMatrixTimes(const TangentVector& a, TangentVector* out);

  // ---- results -------------------------------------------------------------------------------
  const MassMatrix& M() const { return mass_matrix_; }
  const TangentVector& h() const { return nonlinear_; }                // N, N*m (dual to v)
  const CentroidalMatrix& Cmm() const { return cmm_; }                 // C, thesis Eq. 3.8
  const Vec6& CmmDotV() const { return cmm_dot_v_; }                   // Cdot v, no gravity
  const Vec6& CentroidalMomentum() const { return centroidal_momentum_; }  // C v: [P; L at CoM]
  static constexpr double Mass() { return Model::kTotalMass_kg; }
  Vec3 CoM() const { return base_pos_ + com_rel_; }                    // m, world
  Vec3 CoMVelocity() const { return centroidal_momentum_.template head<3>() / Mass(); }
  void CoMJacobian(ComJacobian* jcom) const { *jcom = cmm_.template topRows<3>() / Mass(); }
  Vec3 CoMJdotV() const { return cmm_dot_v_.template head<3>() / Mass(); }
  double KineticEnergy() const { return kinetic_energy_; }            // J
  double PotentialEnergy() const { return -Mass() * gravity_.dot(CoM()); }  // J, zero at z = 0

  // Body b (0 = base): rotation (body axes in world) and origin position in the world.
  const Mat3& BodyRotation(int b) const { return rot_[Index(b)]; }
  Vec3 BodyPosition(int b) const { return base_pos_ + pos_[Index(b)]; }

  // Frames (indices into Model::kFrames). kOutOfRange for a bad index (outputs zeroed).
  Status FramePlacement(int frame, Mat3* rot_world, Vec3* pos_world) const;
  // J (6 x nv): [frame origin linear velocity; angular velocity], world axes (after stage 1).
  Status FrameJacobian(int frame, Jacobian* jac) const;
  // Jdot v: [classical acceleration of the frame origin; angular acceleration] at a = 0, world
  // axes, no gravity (after stages 1 and 3).
  Status FrameJdotV(int frame, Vec6* jdot_v) const;
  // J v: [frame origin velocity; angular velocity], world axes (after stages 1 and 3).
  Status FrameVelocity(int frame, Vec6* vel) const;

 private:
  static constexpr std::size_t Index(int i) { return static_cast<std::size_t>(i); }
  static constexpr int Parent(int b) { return Model::kBodies[Index(b)].parent; }
  void FramePoint(int frame, Mat3* rot, Vec3* rel) const;  // rel: origin minus base origin
  void SetNeutral();
  template <bool kWithMassMatrix>
  void CompositeColumns();
  void VelocityPass(const TangentVector& v);

  // Constant model data copied into aligned Eigen types.
  std::array<Mat3, kNumBodies> inertia_com_{};      // about the CoM, body axes
  std::array<Vec3, kNumBodies> com_body_{};         // CoM in the body frame
  std::array<Mat3, kNumJoints> joint_rot_{};        // joint frame in parent body frame
  std::array<Vec3, kNumJoints> joint_pos_{};
  std::array<Vec3, kNumJoints> joint_axis_{};

  Vec3 gravity_ = Vec3(0.0, 0.0, -robot::kGravity_mps2);

  // Stage 1 (world axes; positions relative to base_pos_).
  Vec3 base_pos_ = Vec3::Zero();
  std::array<Mat3, kNumBodies> rot_{};
  std::array<Vec3, kNumBodies> pos_{};
  std::array<Vec6, kNumBodies> motion_{};           // S_i of the joint moving body i (i >= 1)
  std::array<SpatialInertia, kNumBodies> inertia_{};
  std::array<SpatialInertia, kNumBodies> composite_{};
  Vec3 com_rel_ = Vec3::Zero();

  // Stage 2.
  MassMatrix mass_matrix_ = MassMatrix::Zero();
  CentroidalMatrix cmm_ = CentroidalMatrix::Zero();

  // Stage 3.
  std::array<Vec6, kNumBodies> vel_{};
  std::array<Vec6, kNumBodies> bias_acc_{};         // at a = 0, without gravity
  std::array<Vec6, kNumBodies> force_{};            // subtree force sums (gravity included)
  TangentVector nonlinear_ = TangentVector::Zero();
  Vec6 cmm_dot_v_ = Vec6::Zero();
  Vec6 centroidal_momentum_ = Vec6::Zero();
  double kinetic_energy_ = 0.0;

  // MassMatrixTimes scratch.
  std::array<Vec6, kNumBodies> acc_scratch_{};
  std::array<Vec6, kNumBodies> force_scratch_{};
};

// ---- implementation --------------------------------------------------------------------------

template <class ModelT>
Dynamics<ModelT>::Dynamics() {
  for (int b = 0; b < kNumBodies; ++b) {
    const BodyInfo& info = Model::kBodies[Index(b)];
    const double* i = info.inertia;
    inertia_com_[Index(b)] << i[0], i[1], i[2], i[1], i[3], i[4], i[2], i[4], i[5];
    com_body_[Index(b)] = Vec3(info.com_m[0], info.com_m[1], info.com_m[2]);
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const JointInfo& info = Model::kJoints[Index(j)];
    joint_rot_[Index(j)] = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(info.origin_rot);
    joint_pos_[Index(j)] = Vec3(info.origin_pos_m[0], info.origin_pos_m[1], info.origin_pos_m[2]);
    joint_axis_[Index(j)] = Vec3(info.axis[0], info.axis[1], info.axis[2]);
  }
  SetNeutral();
}

template <class ModelT>
void Dynamics<ModelT>::SetNeutral() {
  IgnoreStatus(ComputeKinematics(NeutralConfiguration<Model>()),
               "the neutral configuration is valid");
  ComputeMassMatrix();
  IgnoreStatus(ComputeVelocityTerms(TangentVector::Zero()), "zero velocity is valid");
}

template <class ModelT>
Status Dynamics<ModelT>::ComputeKinematics(const ConfigVector& q) {
  const double qnorm = BaseQuaternion(q).norm();
  if (!q.allFinite() || !(std::fabs(qnorm - 1.0) <= kQuaternionNormTolerance)) {
    IgnoreStatus(ComputeKinematics(NeutralConfiguration<Model>()),
                 "the neutral configuration is valid");
    return Status::kInvalidInput;
  }
  base_pos_ = q.template head<3>();
  rot_[0] = BaseQuaternion(q).normalized().toRotationMatrix();
  pos_[0].setZero();
  motion_[0].setZero();
  for (int k = 1; k < kNumBodies; ++k) {
    const int j = k - 1;
    const JointInfo& info = Model::kJoints[Index(j)];
    const std::size_t p = Index(info.parent_body);
    const std::size_t kk = Index(k);
    Mat3 rot0;  // joint frame at q = 0, world axes
    if (info.origin_rot_identity) {
      rot0 = rot_[p];
    } else {
      rot0.noalias() = rot_[p] * joint_rot_[Index(j)];
    }
    Vec3 pos = pos_[p];
    pos.noalias() += rot_[p] * joint_pos_[Index(j)];
    Vec3 axis_world;
    if (info.axis_index >= 0) {
      axis_world = info.axis_sign * rot0.col(info.axis_index);
    } else {
      axis_world.noalias() = rot0 * joint_axis_[Index(j)];
    }
    const double qj = q(7 + j);
    if (info.type == JointType::kPrismatic) {
      pos += qj * axis_world;
      rot_[kk] = rot0;
      motion_[kk].template head<3>() = axis_world;
      motion_[kk].template tail<3>().setZero();
    } else {
      const double s = std::sin(qj), c = std::cos(qj);
      if (info.axis_index >= 0) {
        // Rotation about +-e_i: only the two other columns change.
        const int i1 = (info.axis_index + 1) % 3, i2 = (info.axis_index + 2) % 3;
        const double ss = info.axis_sign * s;
        rot_[kk].col(info.axis_index) = rot0.col(info.axis_index);
        rot_[kk].col(i1) = c * rot0.col(i1) + ss * rot0.col(i2);
        rot_[kk].col(i2) = c * rot0.col(i2) - ss * rot0.col(i1);
      } else {
        // Rodrigues: R(q) = 1 + s [a]x + (1 - c) [a]x^2 about the joint-frame axis.
        const Mat3 k_axis = Skew(joint_axis_[Index(j)]);
        const Mat3 rj = Mat3::Identity() + s * k_axis + (1.0 - c) * (k_axis * k_axis);
        rot_[kk].noalias() = rot0 * rj;
      }
      motion_[kk].template head<3>() = pos.cross(axis_world);
      motion_[kk].template tail<3>() = axis_world;
    }
    pos_[kk] = pos;
  }
  for (int b = 0; b < kNumBodies; ++b) {
    const std::size_t bb = Index(b);
    Vec3 com = pos_[bb];
    com.noalias() += rot_[bb] * com_body_[bb];
    Mat3 tmp;
    tmp.noalias() = rot_[bb] * inertia_com_[bb];
    Mat3 i_world;
    i_world.noalias() = tmp * rot_[bb].transpose();
    inertia_[bb] = MakeSpatialInertia(Model::kBodies[bb].mass_kg, com, i_world);
    composite_[bb] = inertia_[bb];
  }
  for (int b = kNumBodies - 1; b > 0; --b) composite_[Index(Parent(b))].Add(composite_[Index(b)]);
  com_rel_ = composite_[0].h / composite_[0].mass;
  return Status::kOk;
}

template <class ModelT>
template <bool kWithMassMatrix>
void Dynamics<ModelT>::CompositeColumns() {
  const Mat3& r0 = rot_[0];
  const SpatialInertia& root = composite_[0];
  const double m = root.mass;
  const Vec3& c = com_rel_;
  if constexpr (kWithMassMatrix) {
    // Base block: S_0 = diag(R, R), so M_bb = S_0^T Ic_0 S_0 in base axes.
    const Vec3 hb = r0.transpose() * root.h;
    Mat3 ib;
    ib.noalias() = r0.transpose() * (root.rot * r0);
    ib = 0.5 * (ib + ib.transpose()).eval();  // exactly symmetric (rounding differs per triangle)
    mass_matrix_.template block<3, 3>(0, 0) = m * Mat3::Identity();
    mass_matrix_.template block<3, 3>(0, 3) = -Skew(hb);
    mass_matrix_.template block<3, 3>(3, 0) = Skew(hb);
    mass_matrix_.template block<3, 3>(3, 3) = ib;
  }
  // CMM base block: [[m R, -m [c]x R], [0, I_G R]], I_G the inertia about the CoM.
  Mat3 i_g = root.rot;
  i_g.diagonal().array() -= m * c.squaredNorm();
  i_g.noalias() += (m * c) * c.transpose();
  cmm_.template block<3, 3>(0, 0) = m * r0;
  cmm_.template block<3, 3>(0, 3) = -m * (Skew(c) * r0);
  cmm_.template block<3, 3>(3, 0).setZero();
  cmm_.template block<3, 3>(3, 3).noalias() = i_g * r0;
  for (int k = 1; k < kNumBodies; ++k) {
    const std::size_t kk = Index(k);
    const int col = 5 + k;
    const Vec6 f = composite_[kk].Apply(motion_[kk]);  // Ic_k S_k
    if constexpr (kWithMassMatrix) {
      mass_matrix_(col, col) = motion_[kk].dot(f);
      for (int j = Parent(k); j > 0; j = Parent(j)) {  // ancestors; parent < child bounds it
        const double mij = motion_[Index(j)].dot(f);
        mass_matrix_(5 + j, col) = mij;
        mass_matrix_(col, 5 + j) = mij;
      }
      const Vec3 f_lin = r0.transpose() * f.template head<3>();
      const Vec3 f_ang = r0.transpose() * f.template tail<3>();
      mass_matrix_.template block<3, 1>(0, col) = f_lin;
      mass_matrix_.template block<3, 1>(3, col) = f_ang;
      mass_matrix_.template block<1, 3>(col, 0) = f_lin.transpose();
      mass_matrix_.template block<1, 3>(col, 3) = f_ang.transpose();
    }
    cmm_.col(col) = ShiftForce(f, c);
  }
}

template <class ModelT>
void Dynamics<ModelT>::VelocityPass(const TangentVector& v) {
  const Mat3& r0 = rot_[0];
  vel_[0].template head<3>().noalias() = r0 * v.template head<3>();
  vel_[0].template tail<3>().noalias() = r0 * v.template segment<3>(3);
  bias_acc_[0].setZero();  // S_0-dot v_0 = V_0 x V_0 = 0
  Vec6 a_gravity;
  a_gravity << gravity_, 0.0, 0.0, 0.0;
  Vec6 momentum = Vec6::Zero();
  double twice_kinetic = 0.0;
  for (int b = 0; b < kNumBodies; ++b) {
    const std::size_t bb = Index(b);
    if (b > 0) {
      const std::size_t p = Index(Parent(b));
      const Vec6 sqd = motion_[bb] * v(5 + b);
      vel_[bb] = vel_[p] + sqd;
      bias_acc_[bb] = bias_acc_[p] + CrossMotion(vel_[bb], sqd);
    }
    const Vec6 iv = inertia_[bb].Apply(vel_[bb]);
    momentum += iv;
    twice_kinetic += vel_[bb].dot(iv);
    force_[bb] = inertia_[bb].Apply(bias_acc_[bb] - a_gravity) + CrossForce(vel_[bb], iv);
  }
  for (int b = kNumBodies - 1; b > 0; --b) {
    const std::size_t bb = Index(b);
    force_[Index(Parent(b))] += force_[bb];
    nonlinear_(5 + b) = motion_[bb].dot(force_[bb]);
  }
  nonlinear_.template head<3>().noalias() = r0.transpose() * force_[0].template head<3>();
  nonlinear_.template segment<3>(3).noalias() = r0.transpose() * force_[0].template tail<3>();
  // Remove gravity from the root force (its wrench is [m g; h x g] about the base origin), then
  // move to the CoM: the rate of change of centroidal momentum at a = 0.
  const SpatialInertia& root = composite_[0];
  Vec6 f_no_gravity = force_[0];
  f_no_gravity.template head<3>() += root.mass * gravity_;
  f_no_gravity.template tail<3>() += root.h.cross(gravity_);
  cmm_dot_v_ = ShiftForce(f_no_gravity, com_rel_);
  centroidal_momentum_ = ShiftForce(momentum, com_rel_);
  kinetic_energy_ = 0.5 * twice_kinetic;
}

template <class ModelT>
Status Dynamics<ModelT>::ComputeVelocityTerms(const TangentVector& v) {
  if (!v.allFinite()) {
    VelocityPass(TangentVector::Zero());
    return Status::kInvalidInput;
  }
  VelocityPass(v);
  return Status::kOk;
}

template <class ModelT>
Status Dynamics<ModelT>::Update(const ConfigVector& q, const TangentVector& v) {
  const Status sq = ComputeKinematics(q);
  ComputeMassMatrix();
  const Status sv = ComputeVelocityTerms(Ok(sq) ? v : TangentVector::Zero());
  return Ok(sq) ? sv : sq;
}

template <class ModelT>
Status Dynamics<ModelT>::MassMatrixTimes(const TangentVector& a, TangentVector* out) {
  if (!a.allFinite()) {
    out->setZero();
    return Status::kInvalidInput;
  }
  const Mat3& r0 = rot_[0];
  acc_scratch_[0].template head<3>().noalias() = r0 * a.template head<3>();
  acc_scratch_[0].template tail<3>().noalias() = r0 * a.template segment<3>(3);
  force_scratch_[0] = inertia_[0].Apply(acc_scratch_[0]);
  for (int b = 1; b < kNumBodies; ++b) {
    const std::size_t bb = Index(b);
    acc_scratch_[bb] = acc_scratch_[Index(Parent(b))] + motion_[bb] * a(5 + b);
    force_scratch_[bb] = inertia_[bb].Apply(acc_scratch_[bb]);
  }
  for (int b = kNumBodies - 1; b > 0; --b) {
    const std::size_t bb = Index(b);
    force_scratch_[Index(Parent(b))] += force_scratch_[bb];
    (*out)(5 + b) = motion_[bb].dot(force_scratch_[bb]);
  }
  out->template head<3>().noalias() = r0.transpose() * force_scratch_[0].template head<3>();
  out->template segment<3>(3).noalias() = r0.transpose() * force_scratch_[0].template tail<3>();
  return Status::kOk;
}

template <class ModelT>
Status Dynamics<ModelT>::InverseDynamics(const ConfigVector& q, const TangentVector& v,
                                         const TangentVector& a, TangentVector* tau) {
  if (!q.allFinite() || !v.allFinite() || !a.allFinite()) {
    tau->setZero();
    return Status::kInvalidInput;
  }
  const Status sq = ComputeKinematics(q);
  if (!Ok(sq)) {
    IgnoreStatus(ComputeVelocityTerms(TangentVector::Zero()), "zero velocity is valid");
    tau->setZero();
    return sq;
  }
  IgnoreStatus(ComputeVelocityTerms(v), "v was checked finite above");
  IgnoreStatus(MassMatrixTimes(a, tau), "a was checked finite above");
  *tau += nonlinear_;
  return Status::kOk;
}

template <class ModelT>
void Dynamics<ModelT>::FramePoint(int frame, Mat3* rot, Vec3* rel) const {
  const FrameInfo& info = Model::kFrames[Index(frame)];
  const std::size_t b = Index(info.body);
  if (info.is_body) {
    *rot = rot_[b];
    *rel = pos_[b];
    return;
  }
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r_local(info.rot);
  rot->noalias() = rot_[b] * r_local;
  *rel = pos_[b];
  rel->noalias() += rot_[b] * Vec3(info.pos_m[0], info.pos_m[1], info.pos_m[2]);
}

template <class ModelT>
Status Dynamics<ModelT>::FramePlacement(int frame, Mat3* rot_world, Vec3* pos_world) const {
  if (frame < 0 || frame >= kNumFrames) {
    rot_world->setZero();
    pos_world->setZero();
    return Status::kOutOfRange;
  }
  FramePoint(frame, rot_world, pos_world);
  *pos_world += base_pos_;
  return Status::kOk;
}

template <class ModelT>
Status Dynamics<ModelT>::FrameJacobian(int frame, Jacobian* jac) const {
  jac->setZero();
  if (frame < 0 || frame >= kNumFrames) return Status::kOutOfRange;
  Mat3 rot;
  Vec3 r;
  FramePoint(frame, &rot, &r);
  for (int j = Model::kFrames[Index(frame)].body; j > 0; j = Parent(j)) {
    const Vec6& s = motion_[Index(j)];
    jac->template block<3, 1>(0, 5 + j) = s.template head<3>() + s.template tail<3>().cross(r);
    jac->template block<3, 1>(3, 5 + j) = s.template tail<3>();
  }
  const Mat3& r0 = rot_[0];
  jac->template block<3, 3>(0, 0) = r0;
  jac->template block<3, 3>(0, 3).noalias() = -Skew(r) * r0;
  jac->template block<3, 3>(3, 3) = r0;
  return Status::kOk;
}

template <class ModelT>
Status Dynamics<ModelT>::FrameVelocity(int frame, Vec6* vel) const {
  if (frame < 0 || frame >= kNumFrames) {
    vel->setZero();
    return Status::kOutOfRange;
  }
  Mat3 rot;
  Vec3 r;
  FramePoint(frame, &rot, &r);
  const Vec6& body_vel = vel_[Index(Model::kFrames[Index(frame)].body)];
  vel->template head<3>() = body_vel.template head<3>() + body_vel.template tail<3>().cross(r);
  vel->template tail<3>() = body_vel.template tail<3>();
  return Status::kOk;
}

template <class ModelT>
Status Dynamics<ModelT>::FrameJdotV(int frame, Vec6* jdot_v) const {
  if (frame < 0 || frame >= kNumFrames) {
    jdot_v->setZero();
    return Status::kOutOfRange;
  }
  Mat3 rot;
  Vec3 r;
  FramePoint(frame, &rot, &r);
  const std::size_t b = Index(Model::kFrames[Index(frame)].body);
  const Vec3 w = vel_[b].template tail<3>();
  const Vec3 v_point = vel_[b].template head<3>() + w.cross(r);
  const Vec3 alpha = bias_acc_[b].template tail<3>();
  // Classical acceleration of a body point from the spatial acceleration [a_s; alpha] at the
  // (fixed) reference point: a_s + alpha x r + w x v_point.
  jdot_v->template head<3>() = bias_acc_[b].template head<3>() + alpha.cross(r) + w.cross(v_point);
  jdot_v->template tail<3>() = alpha;
  return Status::kOk;
}

}  // namespace fw::model
