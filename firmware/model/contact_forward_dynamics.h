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
// Q^T (EoM) do not contain lambda, so qdd solves the square system of Eq. 6.7
//     M_QR qdd = [S_u Q^T M; J] qdd = [S_u Q^T (S tau - h); -Jdot v].
// It is solved by its block structure: with qdd = Q [a; u], M_QR Q = [W21 W22; R^T 0] where
// W = Q^T M Q, so R^T a = -Jdot v (triangular), W22 u = S_u Q^T (S tau - h) - W21 a (Cholesky:
// W22 is M on the null space of J, positive definite), and lambda from the first rows:
// R lambda = W11 a + W12 u - S_c Q^T (S tau - h). No contact: M qdd = S tau - h (Cholesky).
// Contact force limits (friction cone, unilateral) are not modelled, as in the thesis
// ("assuming no contact force constraints"). The factorisations are written out here (Eigen's
// LLT / LU / QR keep blocked dynamic-size paths that reference the heap).
#pragma once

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
  using Square = Mat<kNv, kNv>;
  bool Factor(int rows);                       // Householder QR of J^T (rows columns)
  template <class V>
  void ApplyQt(int rows, V* x) const;          // x <- Q^T x
  template <class V>
  void ApplyQ(int rows, V* x) const;           // x <- Q x
  template <class V>
  void Reflect(int i, V* x) const;             // x <- H_i x (H_i symmetric, its own inverse)
  static bool CholeskySolve(const Square& a, int off, Square* l, TangentVector* x);

  int rows_ = 0;
  Mat<kMaxRows, kNv> jac_ = Mat<kMaxRows, kNv>::Zero();
  WrenchVector jdot_v_ = WrenchVector::Zero();
  // QR: column i holds R's column i above and on the diagonal, reflector i's tail below it.
  Mat<kNv, kMaxRows> qr_ = Mat<kNv, kMaxRows>::Zero();
  std::array<double, kMaxRows> tau_qr_{};
  Square mass_ = Square::Zero();   // M + S^T D S
  Square w_ = Square::Zero();      // Q^T (M + S^T D S) Q
  Square chol_ = Square::Zero();   // Cholesky factor of W22 (or of M without contact)
};

// ---- implementation --------------------------------------------------------------------------

template <class ModelT>
bool ContactForwardDynamics<ModelT>::Factor(int rows) {
  for (int c = 0; c < rows; ++c) qr_.col(c) = jac_.row(c).transpose();
  double r_max = 0.0, r_min = INFINITY;
  for (int i = 0; i < rows; ++i) {
    // Reflector H_i = I - tau v v^T (v_i = 1) with H_i x = [s; 0] on rows i.. of column i.
    double norm2 = 0.0;
    for (int r = i; r < kNv; ++r) norm2 += qr_(r, i) * qr_(r, i);
    const double alpha = qr_(i, i);
    const double norm = std::sqrt(norm2);
    if (!(norm > 0.0)) return false;
    const double s = alpha >= 0.0 ? -norm : norm;
    const double scale = 1.0 / (alpha - s);
    for (int r = i + 1; r < kNv; ++r) qr_(r, i) *= scale;
    const double t = (s - alpha) / s;
    tau_qr_[static_cast<std::size_t>(i)] = t;
    qr_(i, i) = s;
    for (int j = i + 1; j < rows; ++j) {
      double w = qr_(i, j);
      for (int r = i + 1; r < kNv; ++r) w += qr_(r, i) * qr_(r, j);
      w *= t;
      qr_(i, j) -= w;
      for (int r = i + 1; r < kNv; ++r) qr_(r, j) -= w * qr_(r, i);
    }
    r_max = std::fmax(r_max, std::fabs(s));
    r_min = std::fmin(r_min, std::fabs(s));
  }
  return r_min > kRankTolerance * r_max;
}

template <class ModelT>
template <class V>
void ContactForwardDynamics<ModelT>::Reflect(int i, V* x) const {
  double w = (*x)(i);
  for (int r = i + 1; r < kNv; ++r) w += qr_(r, i) * (*x)(r);
  w *= tau_qr_[static_cast<std::size_t>(i)];
  (*x)(i) -= w;
  for (int r = i + 1; r < kNv; ++r) (*x)(r) -= w * qr_(r, i);
}

template <class ModelT>
template <class V>
void ContactForwardDynamics<ModelT>::ApplyQt(int rows, V* x) const {
  for (int i = 0; i < rows; ++i) Reflect(i, x);  // Q^T = H_{k-1} ... H_0
}

template <class ModelT>
template <class V>
void ContactForwardDynamics<ModelT>::ApplyQ(int rows, V* x) const {
  for (int i = rows - 1; i >= 0; --i) Reflect(i, x);  // Q = H_0 ... H_{k-1}
}

// Solves a[off.., off..] y = x[off..] in place (x[off..] <- y); l receives the factor. false when
// the block is not positive definite.
template <class ModelT>
bool ContactForwardDynamics<ModelT>::CholeskySolve(const Square& a, int off, Square* l, TangentVector* x) {
  for (int j = off; j < kNv; ++j) {
    double d = a(j, j);
    for (int k = off; k < j; ++k) d -= (*l)(j, k) * (*l)(j, k);
    if (!(d > 0.0)) return false;
    const double ljj = std::sqrt(d);
    (*l)(j, j) = ljj;
    for (int i = j + 1; i < kNv; ++i) {
      double e = a(i, j);
      for (int k = off; k < j; ++k) e -= (*l)(i, k) * (*l)(j, k);
      (*l)(i, j) = e / ljj;
    }
  }
  for (int i = off; i < kNv; ++i) {  // L z = x
    double e = (*x)(i);
    for (int k = off; k < i; ++k) e -= (*l)(i, k) * (*x)(k);
    (*x)(i) = e / (*l)(i, i);
  }
  for (int i = kNv - 1; i >= off; --i) {  // L^T y = z
    double e = (*x)(i);
    for (int k = i + 1; k < kNv; ++k) e -= (*l)(k, i) * (*x)(k);
    (*x)(i) = e / (*l)(i, i);
  }
  return true;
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
  const int k = rows_;
  Status s = Status::kOk;
  if (k == 0) {
    *qdd = tau_minus_h;
    if (!CholeskySolve(mass_, 0, &chol_, qdd)) s = Status::kNumericalFailure;
  } else if (!Factor(k)) {
    s = Status::kNumericalFailure;  // Eq. 6.5 needs linearly independent contact rows
  } else {
    // W = Q^T M Q = H_{k-1} .. H_0 M H_0 .. H_{k-1}: each reflector from both sides, as whole-row
    // and whole-column rank-1 updates with the reflector padded to full length (fixed sizes).
    w_ = mass_;
    for (int i = 0; i < k; ++i) {
      Vec<kNv> v = Vec<kNv>::Zero();
      v(i) = 1.0;
      for (int r = i + 1; r < kNv; ++r) v(r) = qr_(r, i);
      const double t = tau_qr_[static_cast<std::size_t>(i)];
      Eigen::Matrix<double, 1, kNv> row;
      row.noalias() = v.transpose() * w_;
      w_.noalias() -= (t * v) * row;
      Vec<kNv> col;
      col.noalias() = w_ * v;
      w_.noalias() -= (t * col) * v.transpose();
    }
    TangentVector c_vec = tau_minus_h;
    ApplyQt(k, &c_vec);  // Q^T (S tau - h)
    TangentVector y = TangentVector::Zero();
    for (int i = 0; i < k; ++i) {  // R^T a = -Jdot v
      double e = -jdot_v_(i);
      for (int j = 0; j < i; ++j) e -= qr_(j, i) * y(j);
      y(i) = e / qr_(i, i);
    }
    for (int i = k; i < kNv; ++i) {  // W22 u = S_u Q^T (S tau - h) - W21 a
      double e = c_vec(i);
      for (int j = 0; j < k; ++j) e -= w_(i, j) * y(j);
      y(i) = e;
    }
    if (!CholeskySolve(w_, k, &chol_, &y)) {
      s = Status::kNumericalFailure;
    } else {
      for (int i = k - 1; i >= 0; --i) {  // R lambda = W11 a + W12 u - S_c Q^T (S tau - h)
        double e = -c_vec(i);
        for (int j = 0; j < kNv; ++j) e += w_(i, j) * y(j);
        for (int j = i + 1; j < k; ++j) e -= qr_(i, j) * lambda_rows(j);
        lambda_rows(i) = e / qr_(i, i);
      }
      ApplyQ(k, &y);
      *qdd = y;
    }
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
