// steady_state_kalman.h: steady-state Kalman gain of a time-invariant linear system, found at
// start-up by iterating the discrete Riccati recursion to its fixed point (thesis 3.2: one
// steady-state filter per contact state, designed in advance).
#pragma once

#include <cmath>

#include "hal/status.h"
#include "firmware/core/types.h"

namespace fw::estimation {

// Solves S X = B for symmetric positive definite S (plain Cholesky, fixed sizes; Eigen's LLT
// keeps a blocked dynamic-size path that references the heap). false when S is not positive
// definite (X untouched).
template <int M, int C>
bool CholeskySolve(const Mat<M, M>& s, const Mat<M, C>& b, Mat<M, C>* x) {
  Mat<M, M> l = Mat<M, M>::Zero();
  for (int j = 0; j < M; ++j) {
    double d = s(j, j);
    for (int k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    l(j, j) = std::sqrt(d);
    for (int i = j + 1; i < M; ++i) {
      double v = s(i, j);
      for (int k = 0; k < j; ++k) v -= l(i, k) * l(j, k);
      l(i, j) = v / l(j, j);
    }
  }
  Mat<M, C> y = b;
  for (int c = 0; c < C; ++c) {
    for (int i = 0; i < M; ++i) {  // L y = b
      double v = y(i, c);
      for (int k = 0; k < i; ++k) v -= l(i, k) * y(k, c);
      y(i, c) = v / l(i, i);
    }
    for (int i = M - 1; i >= 0; --i) {  // L' x = y
      double v = y(i, c);
      for (int k = i + 1; k < M; ++k) v -= l(k, i) * y(k, c);
      y(i, c) = v / l(i, i);
    }
  }
  *x = y;
  return true;
}

// Solves A X = B for a general square A (Gauss-Jordan with partial pivoting, fixed sizes).
// false when A is singular to working precision (X untouched).
template <int M, int C>
bool LuSolve(const Mat<M, M>& a_in, const Mat<M, C>& b_in, Mat<M, C>* x) {
  Mat<M, M> a = a_in;
  Mat<M, C> b = b_in;
  const double scale = a.cwiseAbs().maxCoeff();
  if (!(scale > 0.0) || !std::isfinite(scale)) return false;
  for (int col = 0; col < M; ++col) {
    int pivot = col;
    for (int r = col + 1; r < M; ++r) {
      if (std::fabs(a(r, col)) > std::fabs(a(pivot, col))) pivot = r;
    }
    if (!(std::fabs(a(pivot, col)) > 1e-14 * scale)) return false;
    if (pivot != col) {
      a.row(pivot).swap(a.row(col));
      b.row(pivot).swap(b.row(col));
    }
    const double inv = 1.0 / a(col, col);
    for (int r = 0; r < M; ++r) {
      if (r == col) continue;
      const double factor = a(r, col) * inv;
      if (factor == 0.0) continue;
      a.row(r) -= factor * a.row(col);
      b.row(r) -= factor * b.row(col);
    }
  }
  for (int r = 0; r < M; ++r) b.row(r) *= 1.0 / a(r, r);
  *x = b;
  return true;
}

// The filter x_k^- = F x_{k-1}^+ (+ input), x_k^+ = x_k^- + K (z_k - H x_k^-), with process noise
// covariance Q and measurement noise covariance R.
template <int N, int M>
struct SteadyStateKalman {
  Mat<N, M> gain = Mat<N, M>::Zero();             // K
  Mat<N, N> prior_cov = Mat<N, N>::Zero();        // P^- at the fixed point
  Mat<N, N> posterior_cov = Mat<N, N>::Zero();    // P^+ = (I - K H) P^-
  int iterations = 0;                             // doubling (or plain Riccati) steps taken
};

// Gain and posterior of a given prior P^-: S = H P H' + R, K = P H' S^-1,
// P^+ = (I-KH) P (I-KH)' + K R K' (Joseph form). false when S is not positive definite.
template <int N, int M>
bool KalmanGainFromPrior(const Mat<M, N>& h, const Mat<M, M>& r, const Mat<N, N>& prior,
                         SteadyStateKalman<N, M>* out) {
  // Coefficient-wise (lazy) products: fixed sizes never take Eigen's heap-blocked GEMM path.
  const Mat<M, N> hp = h.lazyProduct(prior);
  const Mat<M, M> s = hp.lazyProduct(h.transpose()) + r;
  // K = P H' S^-1  <=>  S K' = H P (S and P symmetric).
  Mat<M, N> kt;
  if (!CholeskySolve<M, N>(s, hp, &kt)) return false;
  const Mat<N, M> k = kt.transpose();
  const Mat<N, N> ikh = Mat<N, N>::Identity() - k.lazyProduct(h);
  const Mat<N, N> ikh_p = ikh.lazyProduct(prior);
  const Mat<N, M> kr = k.lazyProduct(r);
  Mat<N, N> post = ikh_p.lazyProduct(ikh.transpose()) + kr.lazyProduct(k.transpose());
  out->gain = k;
  out->prior_cov = prior;
  out->posterior_cov = 0.5 * (post + post.transpose());
  return true;
}

// Plain Riccati recursion P^- <- F P^+ F' + Q from P^- = Q + I, one tick per step, until
// max |K_i - K_{i-1}| <= gain_tol, at most max_iterations steps. Linear convergence: slow modes
// (a bias state) need very many steps; kept as the reference the doubling solver is tested on.
// kOk; kInvalidInput; kNotPositiveDefinite; kIterationLimit (out holds the last iterate).
template <int N, int M>
Status IterateRiccati(const Mat<N, N>& f, const Mat<M, N>& h, const Mat<N, N>& q, const Mat<M, M>& r,
                      int max_iterations, double gain_tol, SteadyStateKalman<N, M>* out) {
  *out = SteadyStateKalman<N, M>{};
  if (!f.allFinite() || !h.allFinite() || !q.allFinite() || !r.allFinite() || max_iterations < 1 ||
      !std::isfinite(gain_tol)) {
    return Status::kInvalidInput;
  }
  Mat<N, N> prior = q + Mat<N, N>::Identity();
  Mat<N, M> k_prev = Mat<N, M>::Constant(1e300);
  for (int it = 1; it <= max_iterations; ++it) {
    if (!KalmanGainFromPrior<N, M>(h, r, prior, out)) return Status::kNotPositiveDefinite;
    out->iterations = it;
    if ((out->gain - k_prev).cwiseAbs().maxCoeff() <= gain_tol) return Status::kOk;
    k_prev = out->gain;
    const Mat<N, N> fp = f.lazyProduct(out->posterior_cov);
    prior = fp.lazyProduct(f.transpose()) + q;
    prior = 0.5 * (prior + prior.transpose()).eval();
  }
  return Status::kIterationLimit;
}

// Steady-state gain by the doubling form of the same Riccati recursion (structure-preserving
// doubling algorithm; step k sums 2^k ticks of the recursion, so convergence is quadratic):
//   A_0 = F', G_0 = H' R^-1 H, X_0 = Q;  W = I + G_k X_k;
//   A_{k+1} = A_k W^-1 A_k,  G_{k+1} = G_k + A_k W^-1 G_k A_k',  X_{k+1} = X_k + A_k' X_k W^-1 A_k,
// X_k -> P^- (the prior covariance of the stationary filter), then K from P^-. Stops when
// max |X_{k+1} - X_k| <= rel_tol * max |X_{k+1}|, at most max_iterations doublings.
// kOk; kInvalidInput for non-finite matrices or max_iterations < 1; kNotPositiveDefinite when R
// or S is not positive definite; kNumericalFailure when W is singular; kIterationLimit (out
// holds the gain of the last iterate).
template <int N, int M>
Status DesignSteadyStateKalman(const Mat<N, N>& f, const Mat<M, N>& h, const Mat<N, N>& q,
                               const Mat<M, M>& r, int max_iterations, double rel_tol,
                               SteadyStateKalman<N, M>* out) {
  *out = SteadyStateKalman<N, M>{};
  if (!f.allFinite() || !h.allFinite() || !q.allFinite() || !r.allFinite() || max_iterations < 1 ||
      !std::isfinite(rel_tol)) {
    return Status::kInvalidInput;
  }
  Mat<M, N> rinv_h;
  if (!CholeskySolve<M, N>(r, h, &rinv_h)) return Status::kNotPositiveDefinite;
  Mat<N, N> a = f.transpose();
  Mat<N, N> g = h.transpose().lazyProduct(rinv_h);
  g = 0.5 * (g + g.transpose()).eval();
  Mat<N, N> x = q;
  Status status = Status::kIterationLimit;
  int it = 0;
  for (it = 1; it <= max_iterations; ++it) {
    const Mat<N, N> w = Mat<N, N>::Identity() + g.lazyProduct(x);
    // W^-1 A and W^-1 G A' (one solve with both right-hand sides).
    Mat<N, 2 * N> rhs;
    rhs.template leftCols<N>() = a;
    rhs.template rightCols<N>() = g.lazyProduct(a.transpose());
    Mat<N, 2 * N> sol;
    if (!LuSolve<N, 2 * N>(w, rhs, &sol)) return Status::kNumericalFailure;
    const Mat<N, N> winv_a = sol.template leftCols<N>();
    const Mat<N, N> winv_gat = sol.template rightCols<N>();
    Mat<N, N> x_next = x + a.transpose().lazyProduct(x).lazyProduct(winv_a);
    Mat<N, N> g_next = g + a.lazyProduct(winv_gat);
    const Mat<N, N> a_next = a.lazyProduct(winv_a);
    x_next = 0.5 * (x_next + x_next.transpose()).eval();
    g_next = 0.5 * (g_next + g_next.transpose()).eval();
    if (!x_next.allFinite()) return Status::kNumericalFailure;
    const double change = (x_next - x).cwiseAbs().maxCoeff();
    x = x_next;
    g = g_next;
    a = a_next;
    if (change <= rel_tol * x.cwiseAbs().maxCoeff()) {
      status = Status::kOk;
      break;
    }
  }
  if (!KalmanGainFromPrior<N, M>(h, r, x, out)) return Status::kNotPositiveDefinite;
  out->iterations = it > max_iterations ? max_iterations : it;
  return status;
}

}  // namespace fw::estimation
