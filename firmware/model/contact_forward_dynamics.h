// contact_forward_dynamics.h: contact-consistent forward dynamics by a QR decomposition of the
// contact Jacobian (thesis 6.2.4, Eq. 6.5-6.7), fixed sizes, no heap.
//
//   static fw::model::ContactForwardDynamics<fw::RobotModel> fd;   // workspace: static storage
//   dyn.Update(q, v);                                              // M, h, kinematics, Jdot v
//   fd.Solve(dyn, contacts, tau_Nm, added_inertia, &qdd, &lambda);
//
// Model: (M + S^T D S) qdd + h = S tau + J^T lambda with J qdd + Jdot v = 0, where J stacks the
// 6-row frame Jacobians ([origin velocity; angular velocity], world axes, dynamics.h) of the
// active contacts (each a rigid 6-D contact: a sole held flat on the ground) and lambda their
// wrenches ([force; moment about the frame origin], world axes, N and N m). S selects the
// joints; D (diagonal, N m s^2/rad, >= 0) is an optional added joint inertia: the implicit part
// of an impedance law evaluated at the end of a step of length dt is (kd + dt kp) dt (see
// estimation/delay_predictor.h); D = 0 gives the plain equations of motion.
//
// Method (Eq. 6.5-6.7): J^T = Q [R; 0] (Householder QR, nv x 6 Nc); the last nv - 6 Nc rows of
// Q^T (EoM) do not contain lambda, so qdd solves the square system
//     [S_u Q^T M; J] qdd = [S_u Q^T (S tau - h); -Jdot v]               (LU, nv x nv),
// and lambda follows from the first rows: R lambda = S_c Q^T (M qdd + h - S tau). No contact:
// M qdd = S tau - h (Cholesky). Contact force limits (friction cone, unilateral) are not
// modelled, as in the thesis ("assuming no contact force constraints").
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <array>
#include <cmath>

#include "firmware/core/types.h"
#include "firmware/model/dynamics.h"
#include "hal/status.h"

namespace fw::model {

template <class ModelT>
class ContactForwardDynamics {
 public:
  using Model = ModelT;
  static constexpr int kNv = Model::kNv;
  static constexpr int kNumJoints = Model::kNumJoints;
  static constexpr int kMaxContacts = 2;  // the two soles; Solve dispatches on 0, 1 or 2
  static constexpr int kContactRows = 6;
  static constexpr int kMaxRows = kMaxContacts * kContactRows;
  using TangentVector = Vec<kNv>;
  using JointVector = Vec<kNumJoints>;
  using WrenchVector = Vec<kMaxRows>;  // [contact 0 wrench; contact 1 wrench], world axes

  // A rank test on R: |R_ii| below this fraction of the largest |R_jj| is a singular contact
  // set (e.g. the same frame twice); the Jacobian's entries are O(1) (m, rad), so this is far
  // below any real configuration (two soles 0.2 m apart: smallest |R_ii| ~ 0.1).
  static constexpr double kRankTolerance = 1e-9;

  struct Contacts {
    std::array<int, kMaxContacts> frame{{-1, -1}};  // Model::kFrames indices
    std::array<bool, kMaxContacts> active{{false, false}};
  };

  // dyn must have been Update()d at the state (kinematics, M and velocity terms). tau_Nm: joint
  // torques; added_inertia: D above (joint order). Writes qdd (nv) and lambda (inactive contacts
  // zero). kOk; kInvalidInput (non-finite tau or D, negative D), kOutOfRange (an active contact
  // with a bad frame index), kNumericalFailure (rank-deficient contact Jacobian, or a non-finite
  // solution): then qdd = 0 and lambda = 0 (a defined output the caller must not integrate).
  Status Solve(const Dynamics<Model>& dyn, const Contacts& contacts, const JointVector& tau_Nm,
               const JointVector& added_inertia, TangentVector* qdd, WrenchVector* lambda);

  // Rows of the last Solve's constraint: J (6 per active contact, in contact order) and Jdot v.
  int num_rows() const { return rows_; }
  const Mat<kMaxRows, kNv>& jacobian() const { return jac_; }
  const WrenchVector& jdot_v() const { return jdot_v_; }

 private:
  template <int kRows>
  Status SolveConstrained(const Mat<kNv, kNv>& m, const TangentVector& rhs_tau_minus_h, TangentVector* qdd,
                          WrenchVector* lambda_rows);

  int rows_ = 0;
  Mat<kMaxRows, kNv> jac_ = Mat<kMaxRows, kNv>::Zero();
  WrenchVector jdot_v_ = WrenchVector::Zero();
  Mat<kNv, kNv> mass_ = Mat<kNv, kNv>::Zero();    // M + S^T D S
  Mat<kNv, kNv> qt_m_ = Mat<kNv, kNv>::Zero();    // Q^T (M + S^T D S)
  Mat<kNv, kNv> m_qr_ = Mat<kNv, kNv>::Zero();    // M_QR of Eq. 6.7
  Eigen::HouseholderQR<Mat<kNv, kContactRows>> qr1_;
  Eigen::HouseholderQR<Mat<kNv, kMaxRows>> qr2_;
  Eigen::PartialPivLU<Mat<kNv, kNv>> lu_;
  Eigen::LLT<Mat<kNv, kNv>> llt_;
};

// ---- implementation --------------------------------------------------------------------------

template <class ModelT>
template <int kRows>
Status ContactForwardDynamics<ModelT>::SolveConstrained(const Mat<kNv, kNv>& m, const TangentVector& tau_minus_h,
                                                        TangentVector* qdd, WrenchVector* lambda_rows) {
  static_assert(kRows == kContactRows || kRows == kMaxRows, "one or two 6-D contacts");
  auto& qr = [this]() -> auto& {
    if constexpr (kRows == kContactRows) {
      return qr1_;
    } else {
      return qr2_;
    }
  }();
  // Eq. 6.5: J^T = Q [R; 0].
  qr.compute(jac_.template topRows<kRows>().transpose());
  const auto& r = qr.matrixQR();
  double r_max = 0.0, r_min = INFINITY;
  for (int i = 0; i < kRows; ++i) {
    r_max = std::fmax(r_max, std::fabs(r(i, i)));
    r_min = std::fmin(r_min, std::fabs(r(i, i)));
  }
  if (!(r_min > kRankTolerance * r_max)) return Status::kNumericalFailure;
  // Eq. 6.6-6.7: the lambda-free rows S_u Q^T of the EoM, stacked on the contact rows.
  qt_m_ = m;
  qt_m_.applyOnTheLeft(qr.householderQ().adjoint());
  TangentVector qt_b = tau_minus_h;
  qt_b.applyOnTheLeft(qr.householderQ().adjoint());
  m_qr_.template topRows<kNv - kRows>() = qt_m_.template bottomRows<kNv - kRows>();
  m_qr_.template bottomRows<kRows>() = jac_.template topRows<kRows>();
  TangentVector beta;
  beta.template head<kNv - kRows>() = qt_b.template tail<kNv - kRows>();
  beta.template tail<kRows>() = -jdot_v_.template head<kRows>();
  lu_.compute(m_qr_);
  *qdd = lu_.solve(beta);
  // R lambda = S_c Q^T ((M + D) qdd + h - S tau) = S_c (Q^T M qdd - Q^T (S tau - h)).
  Vec<kRows> c = qt_m_.template topRows<kRows>() * (*qdd) - qt_b.template head<kRows>();
  r.template topLeftCorner<kRows, kRows>().template triangularView<Eigen::Upper>().solveInPlace(c);
  lambda_rows->template head<kRows>() = c;
  return Status::kOk;
}

template <class ModelT>
Status ContactForwardDynamics<ModelT>::Solve(const Dynamics<Model>& dyn, const Contacts& contacts,
                                             const JointVector& tau_Nm, const JointVector& added_inertia,
                                             TangentVector* qdd, WrenchVector* lambda) {
  qdd->setZero();
  lambda->setZero();
  rows_ = 0;
  if (!tau_Nm.allFinite() || !added_inertia.allFinite() || (added_inertia.array() < 0.0).any()) {
    return Status::kInvalidInput;
  }
  std::array<int, kMaxContacts> row_of{{-1, -1}};
  for (int c = 0; c < kMaxContacts; ++c) {
    const std::size_t i = static_cast<std::size_t>(c);
    if (!contacts.active[i]) continue;
    typename Dynamics<Model>::Jacobian j;
    Vec6 jdv;
    if (!Ok(dyn.FrameJacobian(contacts.frame[i], &j)) || !Ok(dyn.FrameJdotV(contacts.frame[i], &jdv))) {
      rows_ = 0;
      return Status::kOutOfRange;
    }
    jac_.template middleRows<kContactRows>(rows_) = j;
    jdot_v_.template segment<kContactRows>(rows_) = jdv;
    row_of[i] = rows_;
    rows_ += kContactRows;
  }
  mass_ = dyn.M();
  mass_.diagonal().template tail<kNumJoints>() += added_inertia;
  TangentVector tau_minus_h = -dyn.h();
  tau_minus_h.template tail<kNumJoints>() += tau_Nm;
  WrenchVector lambda_rows = WrenchVector::Zero();
  Status s = Status::kOk;
  if (rows_ == 0) {
    llt_.compute(mass_);
    if (llt_.info() != Eigen::Success) {
      s = Status::kNumericalFailure;
    } else {
      *qdd = llt_.solve(tau_minus_h);
    }
  } else if (rows_ == kContactRows) {
    s = SolveConstrained<kContactRows>(mass_, tau_minus_h, qdd, &lambda_rows);
  } else {
    s = SolveConstrained<kMaxRows>(mass_, tau_minus_h, qdd, &lambda_rows);
  }
  if (Ok(s) && (!qdd->allFinite() || !lambda_rows.allFinite())) s = Status::kNumericalFailure;
  if (!Ok(s)) {
    qdd->setZero();
    return s;
  }
  for (int c = 0; c < kMaxContacts; ++c) {
    const std::size_t i = static_cast<std::size_t>(c);
    if (row_of[i] >= 0) lambda->template segment<kContactRows>(kContactRows * c) = lambda_rows.template segment<kContactRows>(row_of[i]);
  }
  return Status::kOk;
}

}  // namespace fw::model
