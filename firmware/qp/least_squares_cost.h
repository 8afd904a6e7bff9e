// least_squares_cost.h: builds G, g of thesis Eq. 3.6 from weighted least-squares blocks (Eq. 3.7).
//
// Each term i is w_i^2/2 |A_i x[c_i : c_i + k_i] - b_i|^2 over a contiguous column range of x, so
//   G += w_i^2 A_i' A_i  (symmetric rank-k update of the lower triangle of one diagonal block),
//   g -= w_i^2 A_i' b_i,  constant += w_i^2 |b_i|^2 / 2,
// and the stacked matrix A of Eq. 3.7 is never formed. The total equals 0.5 |A x - b|^2 with
// A = [w_0 A_0; w_1 A_1; ...], b = [w_0 b_0; ...] (columns outside a term's range are zero).
// Terms are added by name; the names, weights and shapes are kept for logs and diagnostics.
#pragma once

#include <cmath>
#include <cstddef>

#include <Eigen/Core>

#include "firmware/core/fixed_vector.h"
#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/qp/qp_problem.h"

namespace fw::qp {

struct CostTermInfo {
  const char* name = "";  // caller's string literal (not copied)
  double weight = 0.0;
  int rows = 0;
  int first_column = 0;
  int columns = 0;
};

template <int NV, std::size_t MaxTerms = 32>
class LeastSquaresCost {
 public:
  LeastSquaresCost() { Reset(NV); }

  // Starts a new cost over n <= NV variables: G = 0, g = 0, constant = 0, no terms.
  void Reset(int n) {
    n_ = n < 0 ? 0 : (n > NV ? NV : n);
    G_.setZero();
    g_.setZero();
    constant_ = 0.0;
    terms_.Clear();
  }

  // Adds weight^2/2 |A x[first_column : first_column + A.cols()] - b|^2. A is any Eigen
  // expression with b.size() == A.rows() (fixed-size matrices or blocks of them; nothing is
  // allocated). Returns kInvalidInput (nothing added) on a shape mismatch, a column range outside
  // [0, n) or non-finite data; kCapacityExceeded (nothing added) when MaxTerms terms exist.
  template <typename DerivedA, typename DerivedB>
  Status Add(const char* name, double weight, const Eigen::MatrixBase<DerivedA>& A,
             const Eigen::MatrixBase<DerivedB>& b, int first_column = 0) {
    const int rows = static_cast<int>(A.rows());
    const int cols = static_cast<int>(A.cols());
    if (b.size() != rows || first_column < 0 || first_column + cols > n_ || !std::isfinite(weight) ||
        !A.allFinite() || !b.allFinite()) {
      return Status::kInvalidInput;
    }
    if (terms_.full()) return Status::kCapacityExceeded;
    const double w2 = weight * weight;
    // Lower triangle of the diagonal block: G(c+i, c+j) += w2 A(:,i).A(:,j), i >= j.
    for (int j = 0; j < cols; ++j) {
      const auto aj = A.col(j);
      for (int i = j; i < cols; ++i) G_(first_column + i, first_column + j) += w2 * A.col(i).dot(aj);
      g_[first_column + j] -= w2 * aj.dot(b.col(0));
    }
    constant_ += 0.5 * w2 * b.squaredNorm();
    IgnoreStatus(terms_.PushBack(CostTermInfo{name, weight, rows, first_column, cols}),
                 "terms_.full() was checked above");
    return Status::kOk;
  }

  // Adds weight^2/2 |x[first_column : first_column + target.size()] - target|^2 (A = I), the
  // usual regularisation term, in O(k).
  template <typename DerivedB>
  Status AddIdentity(const char* name, double weight, const Eigen::MatrixBase<DerivedB>& target,
                     int first_column = 0) {
    const int cols = static_cast<int>(target.size());
    if (first_column < 0 || first_column + cols > n_ || !std::isfinite(weight) || !target.allFinite()) {
      return Status::kInvalidInput;
    }
    if (terms_.full()) return Status::kCapacityExceeded;
    const double w2 = weight * weight;
    for (int j = 0; j < cols; ++j) {
      G_(first_column + j, first_column + j) += w2;
      g_[first_column + j] -= w2 * target(j);
    }
    constant_ += 0.5 * w2 * target.squaredNorm();
    IgnoreStatus(terms_.PushBack(CostTermInfo{name, weight, cols, first_column, cols}),
                 "terms_.full() was checked above");
    return Status::kOk;
  }

  // Writes G (both triangles, leading n x n), g and the objective constant into a problem
  // whose n must equal this cost's n (kInvalidInput otherwise, problem unchanged).
  template <int NE, int NI>
  Status CopyTo(Problem<NV, NE, NI>* problem) const {
    if (problem->n != n_) return Status::kInvalidInput;
    for (int j = 0; j < n_; ++j) {
      for (int i = j; i < n_; ++i) {
        problem->G(i, j) = G_(i, j);
        problem->G(j, i) = G_(i, j);
      }
    }
    problem->g.head(n_) = g_.head(n_);
    problem->objective_constant = constant_;
    return Status::kOk;
  }

  int n() const { return n_; }
  const Mat<NV, NV>& G_lower() const { return G_; }  // lower triangle valid
  const Vec<NV>& g() const { return g_; }
  double constant() const { return constant_; }
  const FixedVector<CostTermInfo, MaxTerms>& terms() const { return terms_; }

 private:
  int n_ = 0;
  Mat<NV, NV> G_;
  Vec<NV> g_;
  double constant_ = 0.0;
  FixedVector<CostTermInfo, MaxTerms> terms_;
};

}  // namespace fw::qp
