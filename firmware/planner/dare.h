// dare.h: infinite-horizon discrete LQR (Riccati equation) by the structure-preserving doubling
// algorithm, in a bounded number of iterations, for the planner's LQR initialisation.
#pragma once

#include <Eigen/Cholesky>

#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/planner/small_solve.h"

namespace fw::planner {

// Solves P = A'PA - A'PB (R + B'PB)^-1 B'PA + Q for the stabilising P and returns the gain
// K = (R + B'PB)^-1 B'PA (policy u = -K x, cost sum 0.5 x'Qx + 0.5 u'Ru, value 0.5 x'Px).
// Doubling (Chu, Fan & Lin 2005): A_{k+1} = A_k W^-1 A_k, G_{k+1} = G_k + A_k W^-1 G_k A_k',
// H_{k+1} = H_k + A_k' H_k W^-1 A_k with W = I + G_k H_k, G_0 = B R^-1 B', H_0 = Q; H -> P
// quadratically. Returns kOk, kInvalidInput (non-finite), kNotPositiveDefinite (R),
// kIterationLimit (no convergence in max_iterations) or kNumericalFailure (residual too large).
template <int Nx, int Nu>
Status SolveDare(const Mat<Nx, Nx>& a, const Mat<Nx, Nu>& b, const Mat<Nx, Nx>& q,
                 const Mat<Nu, Nu>& r, Mat<Nx, Nx>& p, Mat<Nu, Nx>& k,
                 int max_iterations = 60, double tolerance = 1e-13) {
  p.setZero();
  k.setZero();
  if (!a.allFinite() || !b.allFinite() || !q.allFinite() || !r.allFinite()) {
    return Status::kInvalidInput;
  }
  const Eigen::LLT<Mat<Nu, Nu>> r_llt(r);
  if (r_llt.info() != Eigen::Success) return Status::kNotPositiveDefinite;
  using M = Mat<Nx, Nx>;
  Mat<Nu, Nx> r_inv_bt = b.transpose();
  if (!SolveSmall<Nu, Nx>(r, r_inv_bt)) return Status::kNumericalFailure;
  M ak = a;
  M gk = b * r_inv_bt;
  M hk = q;
  bool converged = false;
  for (int it = 0; it < max_iterations; ++it) {
    const M w = M::Identity() + gk * hk;
    M w_inv_a = ak;
    M w_inv_g = gk;
    if (!SolveSmall<Nx, Nx>(w, w_inv_a) || !SolveSmall<Nx, Nx>(w, w_inv_g)) {
      return Status::kNumericalFailure;
    }
    const M h_next = hk + ak.transpose() * hk * w_inv_a;
    const M g_next = gk + ak * w_inv_g * ak.transpose();
    ak = ak * w_inv_a;
    const double change = (h_next - hk).norm();
    hk = 0.5 * (h_next + h_next.transpose());
    gk = 0.5 * (g_next + g_next.transpose());
    if (!hk.allFinite()) return Status::kNumericalFailure;
    if (change <= tolerance * (1.0 + hk.norm())) {
      converged = true;
      break;
    }
  }
  p = hk;
  const Mat<Nu, Nu> s = r + b.transpose() * p * b;
  const Eigen::LLT<Mat<Nu, Nu>> s_llt(s);
  if (s_llt.info() != Eigen::Success) return Status::kNumericalFailure;
  k = b.transpose() * p * a;
  if (!SolveSmall<Nu, Nx>(s, k)) return Status::kNumericalFailure;
  if (!converged) return Status::kIterationLimit;
  const M residual = a.transpose() * p * a - a.transpose() * p * b * k + q - p;
  if (!(residual.norm() <= 1e-8 * (1.0 + p.norm()))) return Status::kNumericalFailure;
  return Status::kOk;
}

}  // namespace fw::planner
