// qp_problem.h: the data of one dense convex QP (thesis Eq. 3.6) at fixed compile-time capacities.
#pragma once

#include <limits>

#include <Eigen/Core>

#include "firmware/core/types.h"

namespace fw::qp {

// Row-major matrix (one constraint per contiguous row); falls back to column-major for a single
// column, which Eigen requires.
template <int Rows, int Cols>
using RowMat =
    Eigen::Matrix<double, Rows, Cols, (Cols == 1 && Rows != 1) ? Eigen::ColMajor : Eigen::RowMajor>;

// Rows of storage for a capacity of N rows: at least one, because Eigen's fixed-size blocks of a
// zero-row matrix are not vectors. Rows beyond the capacity in use are never read.
constexpr int StorageRows(int n) { return n > 0 ? n : 1; }

// One QP of thesis Eq. 3.6 plus simple bounds:
//
//   minimise    0.5 x'G x + g'x + objective_constant
//   subject to  CE x + ce  = 0          (me rows)
//               CI x + ci >= 0          (mi rows)
//               lower <= x <= upper     (per variable; -inf / +inf means no bound)
//
// NV, NE, NI are the capacities (variables, equalities, inequalities); n, me, mi are the sizes in
// use (n <= NV, me <= NE, mi <= NI), and only the leading n variables, me rows of CE/ce and mi rows
// of CI/ci are read. G must be symmetric positive definite; only its lower triangle (with the
// diagonal) of the leading n x n block is read. Every value read must be finite, except that
// lower may hold -inf and upper +inf. Units are the caller's.
template <int NV, int NE, int NI>
struct Problem {
  static_assert(NV >= 1 && NE >= 0 && NI >= 0, "capacities must be non-negative, NV >= 1");
  static_assert(NV <= 32767 && NI <= 32767, "constraint indices are stored as int16");
  static constexpr int kMaxVariables = NV;
  static constexpr int kMaxEqualities = NE;
  static constexpr int kMaxInequalities = NI;

  Problem() { Clear(NV, NE, NI); }

  // Sets the sizes and resets every coefficient: G, g, CE, ce, CI, ci and the constant to zero,
  // the bounds to -inf / +inf. Sizes are stored as given; Solve rejects out-of-range sizes.
  void Clear(int num_variables, int num_equalities, int num_inequalities) {
    n = num_variables;
    me = num_equalities;
    mi = num_inequalities;
    G.setZero();
    g.setZero();
    CE.setZero();
    ce.setZero();
    CI.setZero();
    ci.setZero();
    lower.setConstant(-std::numeric_limits<double>::infinity());
    upper.setConstant(std::numeric_limits<double>::infinity());
    objective_constant = 0.0;
  }

  int n = NV;   // variables in use
  int me = NE;  // equality rows in use
  int mi = NI;  // inequality rows in use

  Mat<NV, NV> G;                // Hessian (lower triangle read), symmetric positive definite
  Vec<NV> g;                    // linear cost
  RowMat<StorageRows(NE), NV> CE;  // equality rows:   CE x + ce = 0
  Vec<StorageRows(NE)> ce;
  RowMat<StorageRows(NI), NV> CI;  // inequality rows: CI x + ci >= 0
  Vec<StorageRows(NI)> ci;
  Vec<NV> lower;                // lower bounds, -inf = none
  Vec<NV> upper;                // upper bounds, +inf = none
  double objective_constant = 0.0;  // added to the reported objective only
};

}  // namespace fw::qp
