// qp_solver.h: dense Goldfarb-Idnani dual active-set QP solver, fixed capacities, no heap.
//
// Solves the Problem of qp_problem.h. Method: Goldfarb & Idnani (1983), "A numerically stable
// dual method for solving strictly convex quadratic programs": start from the unconstrained
// minimum (or the minimum on a warm-start active set), repeatedly add the most violated
// constraint with a primal-dual step, dropping active constraints whose multiplier would turn
// negative. The factors J (J J' = G^-1, J' N = [R; 0]) are updated by one Householder reflector
// per added constraint and Givens rotations per dropped one. Equalities are installed first as a
// block and never dropped. Simple bounds are constraints with normal +-e_j (O(n) transforms).
//
// All storage is inside the Solver object (declare it static or as a member of a static object;
// sizeof(Solver<48, 6, 90>) is quoted in the README). Solve never allocates, never throws, and
// every loop is bounded by the sizes or by Options::max_iterations.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>

#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/qp/detail/cholesky.h"
#include "firmware/qp/detail/kernels.h"
#include "firmware/qp/detail/qr_update.h"
#include "firmware/qp/qp_options.h"
#include "firmware/qp/qp_problem.h"
#include "firmware/qp/qp_result.h"

namespace fw::qp {

// A new constraint whose transformed normal has a component outside the active span smaller
// than this fraction of its length counts as linearly dependent (duplicated or redundant rows;
// tests/firmware/qp exercise exact duplicates at condition numbers up to 1e8).
inline constexpr double kDependenceTolerance = 1e-10;
// A skipped (linearly dependent) equality must hold within this relative residual, else the
// problem is infeasible.
inline constexpr double kDependentEqualityTolerance = 1e-9;

template <int NV, int NE, int NI>
class Solver {
 public:
  using ProblemType = Problem<NV, NE, NI>;
  using ResultType = Result<NV, NE, NI>;
  static constexpr int kMaxVariables = NV;
  static constexpr int kMaxEqualities = NE;
  static constexpr int kMaxInequalities = NI;

  Solver();

  // Solves problem; returns the status, also stored in result->status (see qp_result.h for what
  // result holds on each status). Statuses: kOk; kInvalidInput (sizes out of range, non-finite
  // data or options); kInfeasible (no point satisfies the constraints, or lower > upper);
  // kNotPositiveDefinite (G + regularization I not positive definite); kIterationLimit
  // (Options::max_iterations or max_proximal_rounds reached); kNumericalFailure (a step broke
  // down). Never allocates.
  Status Solve(const ProblemType& problem, const Options& options, ResultType* result);

  // Forgets the remembered active set, the last solution and the cached factorisation.
  void Reset();

  // Replaces the remembered active set used by the next Solve with Options::warm_start.
  void SetWarmStart(const ActiveSet<NV>& active) {
    warm_ = active;
    final_valid_ = false;
  }
  const ActiveSet<NV>& warm_start_set() const { return warm_; }

 private:
  using Kind = ConstraintKind;
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  // ---- validation ----------------------------------------------------------------------------
  static bool OptionsValid(const Options& o) {
    return o.max_iterations >= 0 && o.max_proximal_rounds >= 1 &&
           std::isfinite(o.feasibility_tolerance) && o.feasibility_tolerance > 0.0 &&
           std::isfinite(o.regularization) && o.regularization >= 0.0 &&
           std::isfinite(o.proximal_tolerance) && o.proximal_tolerance > 0.0;
  }

  // kOk, kInvalidInput (sizes, NaN/Inf) or kInfeasible (lower > upper).
  static Status Validate(const ProblemType& p) {
    if (p.n < 1 || p.n > NV || p.me < 0 || p.me > NE || p.mi < 0 || p.mi > NI) {
      return Status::kInvalidInput;
    }
    const int n = p.n;
    for (int j = 0; j < n; ++j) {
      if (!p.G.col(j).segment(j, n - j).allFinite()) return Status::kInvalidInput;
    }
    if (!p.g.head(n).allFinite() || !std::isfinite(p.objective_constant)) {
      return Status::kInvalidInput;
    }
    for (int i = 0; i < p.me; ++i) {
      if (!p.CE.row(i).head(n).allFinite() || !std::isfinite(p.ce[i])) return Status::kInvalidInput;
    }
    for (int i = 0; i < p.mi; ++i) {
      if (!p.CI.row(i).head(n).allFinite() || !std::isfinite(p.ci[i])) return Status::kInvalidInput;
    }
    bool crossed = false;
    for (int j = 0; j < n; ++j) {
      const double lo = p.lower[j];
      const double up = p.upper[j];
      if (std::isnan(lo) || std::isnan(up) || lo == kInf || up == -kInf) {
        return Status::kInvalidInput;
      }
      if (lo > up) crossed = true;
    }
    return crossed ? Status::kInfeasible : Status::kOk;
  }

  // ---- the solve ---------------------------------------------------------------------------
  Status Run(const ProblemType& p, const Options& o, ResultType* result) {
    result->proximal_rounds = 0;
    if (!OptionsValid(o)) return Status::kInvalidInput;
    Status status = Validate(p);
    if (status != Status::kOk) return status;
    n_ = p.n;
    me_ = p.me;
    mi_ = p.mi;
    const double rho = o.regularization;

    // Rows of CI with zero norm are either always satisfied or make the problem infeasible.
    for (int i = 0; i < mi_; ++i) {
      const double norm = p.CI.row(i).head(n_).norm();
      inv_norm_[i] = norm > 0.0 ? 1.0 / norm : 0.0;
      if (norm == 0.0 && p.ci[i] < 0.0) return Status::kInfeasible;
    }

    const bool had_cache = cache_valid_;
    status = Factorize(p, o, rho);
    if (status != Status::kOk) {
      final_valid_ = false;
      return status;
    }
    // Hot start: G, CE, rho and the rows of the remembered active set are bitwise those of the
    // last optimal solve, so its final factors J, R are still exact for that active set.
    const bool hot = o.warm_start && o.reuse_factorization && had_cache && cache_valid_ && final_valid_ &&
                     FinalRowsUnchanged(p);
    final_valid_ = false;
    if (hot) {
      q_ = q_final_;
    } else {
      q_ = q_eq_;
      for (int k = 0; k < q_eq_; ++k) act_[k] = act_eq_[k];
      J_.topLeftCorner(n_, n_) = J_eq_.topLeftCorner(n_, n_);
      R_.topLeftCorner(n_, n_) = R_eq_.topLeftCorner(n_, n_);
      std::fill(ineq_active_.begin(), ineq_active_.end(), std::uint8_t{0});
      std::fill(lower_active_.begin(), lower_active_.end(), std::uint8_t{0});
      std::fill(upper_active_.begin(), upper_active_.end(), std::uint8_t{0});
      if (o.warm_start) InstallWarmStart(p);
    }

    const bool proximal = rho > 0.0;
    if (proximal) {
      if (have_last_x_ && last_n_ == n_ && o.warm_start) {
        x_prox_.head(n_) = last_x_.head(n_);
      } else {
        x_prox_.head(n_).setZero();
      }
    }
    const int rounds = proximal ? o.max_proximal_rounds : 1;
    bool converged = !proximal;
    for (int round = 0; round < rounds; ++round) {
      result->proximal_rounds = round + 1;
      g_mod_.head(n_) = p.g.head(n_);
      if (proximal) g_mod_.head(n_) -= rho * x_prox_.head(n_);
      status = InnerSolve(p, o);
      if (status != Status::kOk) return status;
      if (!proximal) break;
      const double step = (x_.head(n_) - x_prox_.head(n_)).cwiseAbs().maxCoeff();
      x_prox_.head(n_) = x_.head(n_);
      if (step <= o.proximal_tolerance * (1.0 + x_.head(n_).cwiseAbs().maxCoeff())) {
        converged = true;
        break;
      }
    }
    if (!converged) return Status::kIterationLimit;
    if (!x_.head(n_).allFinite() || !u_.head(q_).allFinite()) return Status::kNumericalFailure;
    Succeed(p, result);
    return Status::kOk;
  }

  // Cholesky of G + rho I, J = L^-T, and the equality constraints installed, unless the cached
  // ones are for bitwise identical G, CE, n, me and rho.
  Status Factorize(const ProblemType& p, const Options& o, double rho) {
    if (o.reuse_factorization && cache_valid_ && key_n_ == n_ && key_me_ == me_ && key_rho_ == rho &&
        SameKey(p)) {
      return Status::kOk;
    }
    cache_valid_ = false;
    final_valid_ = false;
    if (!detail::CholeskyLower(p.G, rho, n_, &R_, &w_)) return Status::kNotPositiveDefinite;
    detail::InverseTranspose(R_, n_, &J_eq_);
    int q = 0;
    for (int i = 0; i < me_; ++i) {
      eq_dependent_[i] = 1;
      if (q >= n_) continue;
      TransformRow(J_eq_, p.CE.row(i), q);
      if (detail::AddColumn(&J_eq_, &R_eq_, n_, q, d_, kDependenceTolerance, &w_, &y1_)) {
        act_[q] = ActiveConstraint{Kind::kEquality, static_cast<std::int16_t>(i)};
        eq_dependent_[i] = 0;
        ++q;
      }
    }
    q_eq_ = q;
    for (int q2 = 0; q2 < q; ++q2) act_eq_[q2] = act_[q2];
    // Remember the key.
    for (int j = 0; j < n_; ++j) G_key_.col(j).segment(j, n_ - j) = p.G.col(j).segment(j, n_ - j);
    for (int i = 0; i < me_; ++i) CE_key_.row(i).head(n_) = p.CE.row(i).head(n_);
    key_n_ = n_;
    key_me_ = me_;
    key_rho_ = rho;
    cache_valid_ = true;
    return Status::kOk;
  }

  bool SameKey(const ProblemType& p) const {
    for (int j = 0; j < n_; ++j) {
      if (std::memcmp(&G_key_(j, j), &p.G(j, j), sizeof(double) * static_cast<std::size_t>(n_ - j)) != 0) {
        return false;
      }
    }
    for (int i = 0; i < me_; ++i) {
      if (std::memcmp(&CE_key_(i, 0), &p.CE(i, 0), sizeof(double) * static_cast<std::size_t>(n_)) != 0) {
        return false;
      }
    }
    return true;
  }

  // True when every active constraint of the last optimal solve still exists with the same
  // row (bounds: still finite; inequality rows bitwise equal to the copies kept in Succeed).
  bool FinalRowsUnchanged(const ProblemType& p) const {
    if (final_n_ != n_ || final_mi_ != mi_ || q_final_ < q_eq_) return false;
    int row = 0;
    for (int k = q_eq_; k < q_final_; ++k) {
      const ActiveConstraint& c = act_[k];
      if (!Exists(p, c)) return false;
      if (c.kind == Kind::kInequality) {
        if (std::memcmp(&final_rows_(row, 0), &p.CI(c.index, 0), sizeof(double) * static_cast<std::size_t>(n_)) !=
            0) {
          return false;
        }
        ++row;
      }
    }
    return true;
  }

  // Adds the remembered active set (those of its constraints that still exist and are
  // independent) to the factors, without moving x.
  void InstallWarmStart(const ProblemType& p) {
    for (const ActiveConstraint& c : warm_) {
      if (q_ >= n_) break;
      if (!Exists(p, c) || IsActive(c)) continue;
      Transform(p, c);
      if (detail::AddColumn(&J_, &R_, n_, q_, d_, kDependenceTolerance, &w_, &y1_)) {
        act_[q_++] = c;
        SetActive(c, 1);
      }
    }
  }

  // From the current active set: x, u by formula, infeasible dependent equalities, negative
  // multipliers dropped (warm start), then Goldfarb-Idnani iterations.
  Status InnerSolve(const ProblemType& p, const Options& o) {
    PrimalDual(p);
    for (int i = 0; i < me_; ++i) {
      if (!eq_dependent_[i]) continue;
      const double res = p.CE.row(i).head(n_).dot(x_.head(n_)) + p.ce[i];
      const double scale = 1.0 + std::abs(p.ce[i]) +
                           p.CE.row(i).head(n_).cwiseAbs().maxCoeff() * x_.head(n_).cwiseAbs().maxCoeff();
      if (std::abs(res) > kDependentEqualityTolerance * scale) return Status::kInfeasible;
    }
    // Dual feasibility of the start: drop the most negative multiplier until none is left.
    for (int guard = 0; guard < NV && q_ > q_eq_; ++guard) {
      int worst = -1;
      double most = 0.0;
      for (int k = q_eq_; k < q_; ++k) {
        if (u_[k] < most) {
          most = u_[k];
          worst = k;
        }
      }
      if (worst < 0) break;
      if (iterations_ >= o.max_iterations) return Status::kIterationLimit;
      ++iterations_;
      Drop(worst);
      PrimalDual(p);
    }
    return Iterate(p, o);
  }

  // Goldfarb-Idnani main loop from a dual feasible (x, u, active set).
  Status Iterate(const ProblemType& p, const Options& o) {
    const int cap = o.max_iterations;
    // Each pass adds one constraint or stops; at most cap adds and drops in total.
    for (int guard = 0; guard <= cap + 1; ++guard) {
      ActiveConstraint c;
      double s_p = 0.0;
      if (!SelectViolated(p, o, &c, &s_p)) return Status::kOk;
      double u_p = 0.0;
      bool added = false;
      // Steps for this constraint: each partial step drops one, at most q of them plus one add.
      for (int inner = 0; inner <= NV + 1 && !added; ++inner) {
        Transform(p, c);
        // z = J2 d2, r = R^-1 d1.
        const double d2_sq = q_ < n_ ? d_.segment(q_, n_ - q_).squaredNorm() : 0.0;
        const double d_sq = d2_sq + d_.head(q_).squaredNorm();
        const bool dependent =
            !(std::sqrt(d2_sq) > kDependenceTolerance * std::sqrt(d_sq));
        if (!dependent) {
          z_.head(n_).setZero();
          detail::AxpyColumns(J_.data() + static_cast<long>(q_) * NV, NV, n_ - q_, d_.data() + q_, z_.data(), n_);
        }
        BackSubstitute();
        double t1 = kInf;
        int l = -1;
        for (int k = q_eq_; k < q_; ++k) {
          if (r_[k] > 0.0) {
            const double ratio = u_[k] / r_[k];
            if (ratio < t1) {
              t1 = ratio;
              l = k;
            }
          }
        }
        const double t2 = dependent ? kInf : std::max(0.0, -s_p / d2_sq);
        if (t1 == kInf && t2 == kInf) return Status::kInfeasible;
        const double t = std::min(t1, t2);
        if (!std::isfinite(t) || t < 0.0) return Status::kNumericalFailure;
        if (iterations_ >= cap) return Status::kIterationLimit;
        ++iterations_;
        if (!dependent) x_.head(n_) += t * z_.head(n_);
        u_.head(q_) -= t * r_.head(q_);
        u_p += t;
        if (!dependent && t2 <= t1) {
          // Same dependence decision as above (tolerance 0 here only rejects an exact zero).
          if (!detail::AddColumn(&J_, &R_, n_, q_, d_, 0.0, &w_, &y1_)) return Status::kNumericalFailure;
          act_[q_] = c;
          u_[q_] = u_p;
          ++q_;
          SetActive(c, 1);
          added = true;
          break;
        }
        Drop(l);
        s_p = Residual(p, c);
      }
      if (!added) return Status::kNumericalFailure;
    }
    return Status::kIterationLimit;
  }

  // Most violated inactive constraint (largest distance past its boundary); false if none is
  // violated by more than the tolerance.
  bool SelectViolated(const ProblemType& p, const Options& o, ActiveConstraint* c, double* s) {
    const double tol = o.feasibility_tolerance * (1.0 + x_.head(n_).cwiseAbs().maxCoeff());
    double best = tol;
    bool found = false;
    if (mi_ > 0) detail::DotColumns(p.CI.data(), NV, mi_, x_.data(), n_, res_.data());
    for (int i = 0; i < mi_; ++i) {
      if (ineq_active_[i]) continue;
      const double res = res_[i] + p.ci[i];
      const double viol = -res * inv_norm_[i];
      if (viol > best) {
        best = viol;
        *c = ActiveConstraint{Kind::kInequality, static_cast<std::int16_t>(i)};
        *s = res;
        found = true;
      }
    }
    for (int j = 0; j < n_; ++j) {
      if (!lower_active_[j] && p.lower[j] - x_[j] > best) {
        best = p.lower[j] - x_[j];
        *c = ActiveConstraint{Kind::kLowerBound, static_cast<std::int16_t>(j)};
        *s = x_[j] - p.lower[j];
        found = true;
      }
      if (!upper_active_[j] && x_[j] - p.upper[j] > best) {
        best = x_[j] - p.upper[j];
        *c = ActiveConstraint{Kind::kUpperBound, static_cast<std::int16_t>(j)};
        *s = p.upper[j] - x_[j];
        found = true;
      }
    }
    return found;
  }

  // ---- constraint access -------------------------------------------------------------------
  bool Exists(const ProblemType& p, const ActiveConstraint& c) const {
    switch (c.kind) {
      case Kind::kInequality: return c.index >= 0 && c.index < mi_ && inv_norm_[c.index] > 0.0;
      case Kind::kLowerBound: return c.index >= 0 && c.index < n_ && std::isfinite(p.lower[c.index]);
      case Kind::kUpperBound: return c.index >= 0 && c.index < n_ && std::isfinite(p.upper[c.index]);
      case Kind::kEquality: return false;
    }
    return false;
  }
  bool IsActive(const ActiveConstraint& c) const {
    switch (c.kind) {
      case Kind::kInequality: return ineq_active_[c.index] != 0;
      case Kind::kLowerBound: return lower_active_[c.index] != 0;
      case Kind::kUpperBound: return upper_active_[c.index] != 0;
      case Kind::kEquality: return true;
    }
    return true;
  }
  void SetActive(const ActiveConstraint& c, std::uint8_t value) {
    switch (c.kind) {
      case Kind::kInequality: ineq_active_[c.index] = value; break;
      case Kind::kLowerBound: lower_active_[c.index] = value; break;
      case Kind::kUpperBound: upper_active_[c.index] = value; break;
      case Kind::kEquality: break;
    }
  }
  // Constraint in the form n'x + b >= 0 (= 0 for equalities): its offset b.
  static double Offset(const ProblemType& p, const ActiveConstraint& c) {
    switch (c.kind) {
      case Kind::kEquality: return p.ce[c.index];
      case Kind::kInequality: return p.ci[c.index];
      case Kind::kLowerBound: return -p.lower[c.index];
      case Kind::kUpperBound: return p.upper[c.index];
    }
    return 0.0;
  }
  double Residual(const ProblemType& p, const ActiveConstraint& c) const {
    switch (c.kind) {
      case Kind::kEquality: return p.CE.row(c.index).head(n_).dot(x_.head(n_)) + p.ce[c.index];
      case Kind::kInequality: return p.CI.row(c.index).head(n_).dot(x_.head(n_)) + p.ci[c.index];
      case Kind::kLowerBound: return x_[c.index] - p.lower[c.index];
      case Kind::kUpperBound: return p.upper[c.index] - x_[c.index];
    }
    return 0.0;
  }
  // d = J' n for the normal of c.
  void Transform(const ProblemType& p, const ActiveConstraint& c) {
    switch (c.kind) {
      case Kind::kEquality: TransformRow(J_, p.CE.row(c.index), 0); break;
      case Kind::kInequality: TransformRow(J_, p.CI.row(c.index), 0); break;
      case Kind::kLowerBound:
        d_.head(n_) = J_.row(c.index).head(n_).transpose();
        break;
      case Kind::kUpperBound:
        d_.head(n_) = -J_.row(c.index).head(n_).transpose();
        break;
    }
  }
  // d = J' row' (all n entries; the first `skip` are not needed but computed anyway when 0).
  template <typename RowExpr>
  void TransformRow(const Mat<NV, NV>& J, const RowExpr& row, int /*skip*/) {
    detail::DotColumns(J.data(), NV, n_, row.data(), n_, d_.data());
  }

  // ---- factor algebra ----------------------------------------------------------------------
  // r = R^-1 d[0:q] (back substitution along R's columns).
  void BackSubstitute() {
    r_.head(q_) = d_.head(q_);
    for (int k = q_ - 1; k >= 0; --k) {
      r_[k] /= R_(k, k);
      if (k > 0) r_.head(k) -= r_[k] * R_.col(k).head(k);
    }
  }

  // x and u of the equality-constrained minimum on the active set (using g_mod_):
  //   y1 = -R^-T b_A, c = J' g, x = J1 y1 - J2 c2, u = R^-1 (y1 + c1).
  void PrimalDual(const ProblemType& p) {
    for (int i = 0; i < q_; ++i) {
      const double acc = i > 0 ? R_.col(i).head(i).dot(y1_.head(i)) : 0.0;
      y1_[i] = (-Offset(p, act_[i]) - acc) / R_(i, i);
    }
    detail::DotColumns(J_.data(), NV, n_, g_mod_.data(), n_, c_.data());
    w_.head(q_) = y1_.head(q_);
    w_.segment(q_, n_ - q_) = -c_.segment(q_, n_ - q_);
    x_.head(n_).setZero();
    detail::AxpyColumns(J_.data(), NV, n_, w_.data(), x_.data(), n_);
    d_.head(q_) = y1_.head(q_) + c_.head(q_);
    BackSubstitute();
    u_.head(q_) = r_.head(q_);
  }

  // Removes active position l (an inequality or bound) from the factors and the lists.
  void Drop(int l) {
    detail::RemoveColumn(&J_, &R_, n_, q_, l);
    SetActive(act_[l], 0);
    for (int k = l; k + 1 < q_; ++k) {
      act_[k] = act_[k + 1];
      u_[k] = u_[k + 1];
    }
    --q_;
  }

  // ---- results -----------------------------------------------------------------------------
  void Succeed(const ProblemType& p, ResultType* result) {
    result->status = Status::kOk;
    result->fallback = false;
    result->x.setZero();
    result->x.head(n_) = x_.head(n_);
    result->y.setZero();
    result->z.setZero();
    result->z_bound.setZero();
    result->active.Clear();
    for (int k = 0; k < q_; ++k) {
      const ActiveConstraint& c = act_[k];
      switch (c.kind) {
        case Kind::kEquality: result->y[c.index] = u_[k]; break;
        case Kind::kInequality: result->z[c.index] = u_[k]; break;
        case Kind::kLowerBound: result->z_bound[c.index] += u_[k]; break;
        case Kind::kUpperBound: result->z_bound[c.index] -= u_[k]; break;
      }
      if (c.kind != Kind::kEquality) {
        IgnoreStatus(result->active.PushBack(c),
                     "the active list holds every constraint the working set can");
      }
    }
    result->objective = EvalObjective(p, result->x);
    warm_ = result->active;
    // Keep the active inequality rows so that a hot start can verify them bitwise.
    int row = 0;
    for (int k = q_eq_; k < q_; ++k) {
      if (act_[k].kind == Kind::kInequality) final_rows_.row(row++).head(n_) = p.CI.row(act_[k].index).head(n_);
    }
    q_final_ = q_;
    final_n_ = n_;
    final_mi_ = mi_;
    final_valid_ = true;
    last_x_ = result->x;
    last_n_ = n_;
    have_last_x_ = true;
  }

  void Fail(const ProblemType& p, Status status, ResultType* result) const {
    result->status = status;
    result->fallback = true;
    result->x.setZero();
    const bool sizes_ok = p.n >= 1 && p.n <= NV;
    if (have_last_x_ && sizes_ok && last_n_ == p.n) result->x = last_x_;
    result->y.setZero();
    result->z.setZero();
    result->z_bound.setZero();
    result->active.Clear();
    result->objective = 0.0;
    if (sizes_ok && status != Status::kInvalidInput) {
      const double f = EvalObjective(p, result->x);
      result->objective = std::isfinite(f) ? f : 0.0;
    }
  }
  static double EvalObjective(const ProblemType& p, const Vec<NV>& x) {
    const int n = p.n;
    double quad = 0.0;
    for (int j = 0; j < n; ++j) {
      quad += p.G(j, j) * x[j] * x[j];
      if (j + 1 < n) quad += 2.0 * x[j] * p.G.col(j).segment(j + 1, n - j - 1).dot(x.segment(j + 1, n - j - 1));
    }
    return 0.5 * quad + p.g.head(n).dot(x.head(n)) + p.objective_constant;
  }

  // ---- state -------------------------------------------------------------------------------
  int n_ = 0, me_ = 0, mi_ = 0;
  int q_ = 0;      // active constraints (equalities first)
  int q_eq_ = 0;   // installed (independent) equalities
  int iterations_ = 0;

  Mat<NV, NV> J_;     // J J' = (G + rho I)^-1, J' N = [R; 0]
  Mat<NV, NV> R_;     // upper triangular q x q (also Cholesky scratch)
  Mat<NV, NV> J_eq_;  // factors after the equality stage (cached)
  Mat<NV, NV> R_eq_;
  Mat<NV, NV> G_key_;          // lower triangle of the G the cache belongs to
  RowMat<StorageRows(NE), NV> CE_key_;      // CE the cache belongs to
  int key_n_ = 0, key_me_ = 0;
  double key_rho_ = 0.0;
  bool cache_valid_ = false;

  Vec<NV> x_, u_, d_, z_, r_, w_, y1_, c_, g_mod_, x_prox_;
  Vec<StorageRows(NI)> inv_norm_;
  Vec<StorageRows(NI)> res_;  // CI x (row residuals without offsets)
  std::array<ActiveConstraint, NV> act_{};
  std::array<ActiveConstraint, NV> act_eq_{};
  std::array<std::uint8_t, StorageRows(NE)> eq_dependent_{};
  std::array<std::uint8_t, StorageRows(NI)> ineq_active_{};
  std::array<std::uint8_t, NV> lower_active_{};
  std::array<std::uint8_t, NV> upper_active_{};

  ActiveSet<NV> warm_;
  RowMat<NV, NV> final_rows_;  // active CI rows of the last optimal solve (hot start check)
  int q_final_ = 0, final_n_ = 0, final_mi_ = 0;
  bool final_valid_ = false;   // J_, R_, act_ and the flags are those of the last optimal solve
  Vec<NV> last_x_;
  int last_n_ = 0;
  bool have_last_x_ = false;
};

// The entry points are defined out of line (not inline), so that `extern template class
// Solver<...>;` in a component's header keeps every other translation unit from compiling the
// solver again at that size: the component's .cc instantiates it once (build time, issue 23).
template <int NV, int NE, int NI>
Solver<NV, NE, NI>::Solver() {
  J_.setZero();
  R_.setZero();
  J_eq_.setZero();
  R_eq_.setZero();
  G_key_.setZero();
  CE_key_.setZero();
  final_rows_.setZero();
  for (Vec<NV>* v : {&x_, &u_, &d_, &z_, &r_, &w_, &y1_, &c_, &g_mod_, &x_prox_}) v->setZero();
  inv_norm_.setZero();
  res_.setZero();
  Reset();
}

template <int NV, int NE, int NI>
Status Solver<NV, NE, NI>::Solve(const ProblemType& problem, const Options& options, ResultType* result) {
  iterations_ = 0;
  Status status = Run(problem, options, result);
  if (status != Status::kOk) Fail(problem, status, result);
  result->iterations = iterations_;
  return status;
}

template <int NV, int NE, int NI>
void Solver<NV, NE, NI>::Reset() {
  warm_.Clear();
  have_last_x_ = false;
  last_n_ = 0;
  last_x_.setZero();
  cache_valid_ = false;
  final_valid_ = false;
}

}  // namespace fw::qp
