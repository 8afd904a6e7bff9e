// small_solve.h: Gaussian elimination with partial pivoting for small fixed-size systems
// A X = B (the DARE's W^-1 A_k etc.). Eigen's LU/LLT solves with a matrix right-hand side go
// through a blocked triangular solver that references malloc, which the firmware may not.
#pragma once

#include <cmath>

#include "firmware/core/types.h"

namespace fw::planner {

// Overwrites b with a^-1 b. Returns false (b unspecified but finite inputs stay finite) when a
// pivot is below 1e-14 times the largest entry of a (numerically singular) or a is not finite.
template <int N, int M>
bool SolveSmall(Mat<N, N> a, Mat<N, M>& b) {
  const double scale = a.cwiseAbs().maxCoeff();
  if (!std::isfinite(scale) || !(scale > 0.0)) return false;
  for (int col = 0; col < N; ++col) {
    int piv = col;
    for (int r = col + 1; r < N; ++r) {
      if (std::fabs(a(r, col)) > std::fabs(a(piv, col))) piv = r;
    }
    if (!(std::fabs(a(piv, col)) > 1e-14 * scale)) return false;
    if (piv != col) {
      a.row(piv).swap(a.row(col));
      b.row(piv).swap(b.row(col));
    }
    const double inv = 1.0 / a(col, col);
    for (int r = col + 1; r < N; ++r) {
      const double f = a(r, col) * inv;
      if (f == 0.0) continue;
      a.row(r).tail(N - col) -= f * a.row(col).tail(N - col);
      b.row(r) -= f * b.row(col);
    }
  }
  for (int col = N - 1; col >= 0; --col) {
    b.row(col) /= a(col, col);
    for (int r = 0; r < col; ++r) b.row(r) -= a(r, col) * b.row(col);
  }
  return b.allFinite();
}

}  // namespace fw::planner
