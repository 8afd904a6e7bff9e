// steady_state_kalman.h: steady-state Kalman gain of a time-invariant linear system, found at
// start-up by iterating the discrete Riccati recursion to its fixed point (thesis 3.2: one
// steady-state filter per contact state, designed in advance).
#pragma once

#include <cmath>

#include "firmware/core/status.h"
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

// The filter x_k^- = F x_{k-1}^+ (+ input), x_k^+ = x_k^- + K (z_k - H x_k^-), with process noise
// covariance Q and measurement noise covariance R.
template <int N, int M>
struct SteadyStateKalman {
  Mat<N, M> gain = Mat<N, M>::Zero();             // K
  Mat<N, N> prior_cov = Mat<N, N>::Zero();        // P^- at the fixed point
  Mat<N, N> posterior_cov = Mat<N, N>::Zero();    // P^+ = (I - K H) P^-
  int iterations = 0;                             // Riccati steps taken
};

// Iterates P^- <- F P^+ F' + Q, S = H P^- H' + R, K = P^- H' S^-1, P^+ = (I-KH) P^- (I-KH)' + K R K'
// (Joseph form) from P^- = Q + I until max |K_i - K_{i-1}| <= gain_tol, at most max_iterations
// times. Returns kOk; kInvalidInput for non-finite matrices or max_iterations < 1;
// kNotPositiveDefinite when S is not positive definite; kIterationLimit when the cap was reached
// (out holds the last iterate). Runs once per configuration, not per tick.
template <int N, int M>
Status DesignSteadyStateKalman(const Mat<N, N>& f, const Mat<M, N>& h, const Mat<N, N>& q,
                               const Mat<M, M>& r, int max_iterations, double gain_tol,
                               SteadyStateKalman<N, M>* out) {
  *out = SteadyStateKalman<N, M>{};
  if (!f.allFinite() || !h.allFinite() || !q.allFinite() || !r.allFinite() || max_iterations < 1 ||
      !std::isfinite(gain_tol)) {
    return Status::kInvalidInput;
  }
  Mat<N, N> prior = q + Mat<N, N>::Identity();
  Mat<N, M> k_prev = Mat<N, M>::Constant(1e300);
  for (int it = 1; it <= max_iterations; ++it) {
    // Coefficient-wise (lazy) products: fixed sizes never take Eigen's heap-blocked GEMM path.
    const Mat<M, N> hp = h.lazyProduct(prior);
    const Mat<M, M> s = hp.lazyProduct(h.transpose()) + r;
    // K = P H' S^-1  <=>  S K' = H P (S and P symmetric).
    Mat<M, N> kt;
    if (!CholeskySolve<M, N>(s, hp, &kt)) return Status::kNotPositiveDefinite;
    const Mat<N, M> k = kt.transpose();
    const Mat<N, N> ikh = Mat<N, N>::Identity() - k.lazyProduct(h);
    const Mat<N, N> ikh_p = ikh.lazyProduct(prior);
    const Mat<N, M> kr = k.lazyProduct(r);
    Mat<N, N> post = ikh_p.lazyProduct(ikh.transpose()) + kr.lazyProduct(k.transpose());
    post = 0.5 * (post + post.transpose()).eval();
    out->gain = k;
    out->prior_cov = prior;
    out->posterior_cov = post;
    out->iterations = it;
    if ((k - k_prev).cwiseAbs().maxCoeff() <= gain_tol) return Status::kOk;
    k_prev = k;
    const Mat<N, N> fp = f.lazyProduct(post);
    prior = fp.lazyProduct(f.transpose()) + q;
    prior = 0.5 * (prior + prior.transpose()).eval();
  }
  return Status::kIterationLimit;
}

}  // namespace fw::estimation
