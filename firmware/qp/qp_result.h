// qp_result.h: what a QP solve returns: status, solution, multipliers, active set, iterations.
#pragma once

#include <cstdint>

#include "firmware/core/fixed_vector.h"
#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/qp/qp_problem.h"

namespace fw::qp {

enum class ConstraintKind : std::uint8_t {
  kEquality = 0,    // row of CE (always active; never listed in Result::active)
  kInequality = 1,  // row of CI
  kLowerBound = 2,  // x[index] >= lower[index]
  kUpperBound = 3,  // x[index] <= upper[index]
};

// One constraint: its kind and its row (kEquality, kInequality) or variable (bounds) index.
struct ActiveConstraint {
  ConstraintKind kind = ConstraintKind::kInequality;
  std::int16_t index = 0;
  bool operator==(const ActiveConstraint&) const = default;
};

// At most n linearly independent constraints are active at once; equalities are not listed.
template <int NV>
using ActiveSet = FixedVector<ActiveConstraint, static_cast<std::size_t>(NV)>;

// Multiplier convention (Lagrangian L = f - y'(CE x + ce) - z'(CI x + ci) - bound terms):
//   G x + g = CE' y + CI' z + z_bound,   z >= 0,   z_bound[j] > 0 only on an active lower bound,
//   z_bound[j] < 0 only on an active upper bound, z[i] (CI_i x + ci_i) = 0.
//
// On status kOk: x is the minimiser; y, z, z_bound its multipliers (zero beyond me, mi, n);
// active lists the active inequalities and bounds (the warm start set of the next solve);
// objective = 0.5 x'Gx + g'x + objective_constant; fallback = false.
// On any other status (kInvalidInput, kInfeasible, kIterationLimit, kNotPositiveDefinite,
// kNumericalFailure): x is the documented fallback, always finite: the last optimal solution of
// this solver if it had one with the same n, else zero; y, z, z_bound are zero; active is empty;
// objective is f at that x (0 when the data are not finite); fallback = true.
template <int NV, int NE, int NI>
struct Result {
  Status status = Status::kNotReady;
  Vec<NV> x = Vec<NV>::Zero();
  Vec<StorageRows(NE)> y = Vec<StorageRows(NE)>::Zero();  // equality multipliers (me used)
  Vec<StorageRows(NI)> z = Vec<StorageRows(NI)>::Zero();  // inequality multipliers (mi used)
  Vec<NV> z_bound = Vec<NV>::Zero();
  ActiveSet<NV> active;
  int iterations = 0;        // active-set changes made (adds and drops of inequalities/bounds)
  int proximal_rounds = 0;   // outer rounds when Options::regularization > 0, else 1
  double objective = 0.0;
  bool fallback = true;
};

}  // namespace fw::qp
