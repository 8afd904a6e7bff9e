// cholesky.h: Cholesky factor of G + rho I and its inverse transpose, on leading n x n blocks.
#pragma once

#include <cmath>

#include "firmware/core/types.h"
#include "firmware/qp/detail/kernels.h"

namespace fw::qp::detail {

// Relative pivot floor: a pivot below this fraction of its diagonal entry means G is not
// (numerically) positive definite. Condition numbers up to 1e8 give pivots near 1e-8 of the
// diagonal, far above it (tests/firmware/qp).
inline constexpr double kPivotFloor = 1e-14;

// Writes into L's lower triangle (leading n x n) the factor of G + rho I = L L', reading only G's
// lower triangle. Left-looking, column by column, with contiguous column updates. Returns false
// when a pivot is not positive (L is then partially written). coef is scratch (length n).
template <int N>
bool CholeskyLower(const Mat<N, N>& G, double rho, int n, Mat<N, N>* L_out, Vec<N>* coef) {
  Mat<N, N>& L = *L_out;
  for (int j = 0; j < n; ++j) {
    const int len = n - j;
    auto col = L.col(j).segment(j, len);
    col = G.col(j).segment(j, len);
    col[0] += rho;
    for (int k = 0; k < j; ++k) (*coef)[k] = -L(j, k);
    AxpyColumns(L.data() + j, N, j, coef->data(), col.data(), len);
    const double pivot = col[0];
    const double diag = G(j, j) + rho;
    if (!(pivot > kPivotFloor * diag) || !(diag > 0.0)) return false;
    const double s = std::sqrt(pivot);
    col[0] = s;
    if (len > 1) col.tail(len - 1) *= 1.0 / s;
  }
  return true;
}

// J = L^{-T} (upper triangular) on the leading n x n block; J's strictly lower part is zeroed.
// Column j solves L' y = e_j by dot products along L's contiguous columns.
template <int N>
void InverseTranspose(const Mat<N, N>& L, int n, Mat<N, N>* J_out) {
  Mat<N, N>& J = *J_out;
  for (int j = 0; j < n; ++j) {
    J(j, j) = 1.0 / L(j, j);
    for (int i = j - 1; i >= 0; --i) {
      const int len = j - i;
      J(i, j) = -L.col(i).segment(i + 1, len).dot(J.col(j).segment(i + 1, len)) / L(i, i);
    }
    if (j + 1 < n) J.col(j).segment(j + 1, n - j - 1).setZero();
  }
}

}  // namespace fw::qp::detail
