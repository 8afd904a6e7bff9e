// qr_update.h: adding and removing one active constraint in the Goldfarb-Idnani factors J, R.
//
// Invariants (Goldfarb & Idnani 1983): J J' = G^{-1} and J' N = [R; 0] for the matrix N of the
// q active constraint normals, R upper triangular q x q. J1 = J[:, 0:q], J2 = J[:, q:n].
#pragma once

#include <cmath>

#include "firmware/core/types.h"
#include "firmware/qp/detail/kernels.h"

namespace fw::qp::detail {

// Appends a constraint whose transformed normal is d = J' n_p (length n). A Householder
// reflector on J[:, q:n] maps d[q:n] to (beta, 0, ..., 0); column q of R becomes
// (d[0:q], beta). Returns false and changes nothing when |d[q:n]| <= dependence_tol * |d|,
// i.e. n_p is (numerically) a combination of the active normals. w, v are scratch (length n).
template <int N>
bool AddColumn(Mat<N, N>* J_io, Mat<N, N>* R_io, int n, int q, const Vec<N>& d,
               double dependence_tol, Vec<N>* w_scratch, Vec<N>* v_scratch) {
  Mat<N, N>& J = *J_io;
  Mat<N, N>& R = *R_io;
  const int len = n - q;
  if (len <= 0) return false;
  const double tail_sq = len > 1 ? d.segment(q + 1, len - 1).squaredNorm() : 0.0;
  const double alpha = d[q];
  const double norm2 = std::sqrt(alpha * alpha + tail_sq);
  const double full = std::sqrt(norm2 * norm2 + d.head(q).squaredNorm());
  if (!(norm2 > dependence_tol * full)) return false;
  R.col(q).head(q) = d.head(q);
  if (tail_sq == 0.0) {
    R(q, q) = alpha;
    return true;
  }
  const double beta = alpha >= 0.0 ? -norm2 : norm2;
  // Reflector H = I - tau v v' with v = (1, d[q+1:n] / (alpha - beta)).
  const double v0 = alpha - beta;
  const double tau = (beta - alpha) / beta;
  const double inv_v0 = 1.0 / v0;
  Vec<N>& w = *w_scratch;
  Vec<N>& v = *v_scratch;
  v[0] = 1.0;
  for (int k = 1; k < len; ++k) v[k] = d[q + k] * inv_v0;
  // w = J2 v, then J2 <- J2 - w (tau v)'.
  double* J2 = J.data() + static_cast<long>(q) * N;
  w.head(n).setZero();
  AxpyColumns(J2, N, len, v.data(), w.data(), n);
  v.head(len) *= tau;
  Rank1Columns(J2, N, len, v.data(), w.data(), n);
  R(q, q) = beta;
  return true;
}

// Removes column l (0 <= l < q) of R, then restores the triangle with Givens rotations on rows
// (k, k+1), k = l..q-2, applying each to columns k, k+1 of J so that J' N = [R; 0] still holds.
template <int N>
void RemoveColumn(Mat<N, N>* J_io, Mat<N, N>* R_io, int n, int q, int l) {
  Mat<N, N>& J = *J_io;
  Mat<N, N>& R = *R_io;
  for (int k = l; k + 1 < q; ++k) R.col(k).head(k + 2) = R.col(k + 1).head(k + 2);
  for (int k = l; k + 1 < q; ++k) {
    const double a = R(k, k);
    const double b = R(k + 1, k);
    if (b == 0.0) continue;
    const double h = std::hypot(a, b);
    const double c = a / h;
    const double s = b / h;
    R(k, k) = h;
    R(k + 1, k) = 0.0;
    for (int j = k + 1; j + 1 < q; ++j) {
      const double r0 = R(k, j);
      const double r1 = R(k + 1, j);
      R(k, j) = c * r0 + s * r1;
      R(k + 1, j) = -s * r0 + c * r1;
    }
    auto jk = J.col(k).head(n);
    auto jk1 = J.col(k + 1).head(n);
    for (int i = 0; i < n; ++i) {
      const double j0 = jk[i];
      const double j1 = jk1[i];
      jk[i] = c * j0 + s * j1;
      jk1[i] = -s * j0 + c * j1;
    }
  }
}

}  // namespace fw::qp::detail
