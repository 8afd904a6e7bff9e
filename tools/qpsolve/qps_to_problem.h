// qps_to_problem.h: turns a parsed QPS model into a fw::qp::Problem of given capacities.
//
// Rows with lo == hi become equalities a'x - lo = 0; other rows give one inequality per finite
// side (a'x - lo >= 0, hi - a'x >= 0); rows open on both sides are dropped. Column bounds become
// the problem's lower/upper. Q (one triangle) fills G's lower triangle and its mirror.
#pragma once

#include <cmath>
#include <string>

#include "firmware/qp/qp_problem.h"
#include "tools/qpsolve/qps_reader.h"

namespace qps {

// Sizes the model needs as a Problem.
struct Sizes {
  int n = 0, me = 0, mi = 0;
};
inline Sizes CountSizes(const Model& m) {
  Sizes s;
  s.n = static_cast<int>(m.columns.size());
  for (const Row& r : m.rows) {
    const double lo = r.Lo(), hi = r.Hi();
    if (lo == hi) {
      ++s.me;
    } else {
      s.mi += std::isfinite(lo) ? 1 : 0;
      s.mi += std::isfinite(hi) ? 1 : 0;
    }
  }
  return s;
}

// Fills *p. Returns false with a message when the model exceeds the capacities (nothing is
// truncated) or has no variables.
template <int NV, int NE, int NI>
bool ToProblem(const Model& m, fw::qp::Problem<NV, NE, NI>* p, std::string* error) {
  const Sizes s = CountSizes(m);
  if (s.n < 1) {
    *error = "problem has no variables";
    return false;
  }
  if (s.n > NV || s.me > NE || s.mi > NI) {
    *error = "problem needs " + std::to_string(s.n) + " variables, " + std::to_string(s.me) + " equalities, " +
             std::to_string(s.mi) + " inequalities; the capacity is " + std::to_string(NV) + ", " +
             std::to_string(NE) + ", " + std::to_string(NI);
    return false;
  }
  p->Clear(s.n, s.me, s.mi);
  for (int j = 0; j < s.n; ++j) {
    p->g[j] = m.c[j];
    p->lower[j] = m.lower[j];
    p->upper[j] = m.upper[j];
  }
  for (const QEntry& e : m.q) {
    p->G(e.row, e.col) += e.value;
    if (e.row != e.col) p->G(e.col, e.row) += e.value;
  }
  p->objective_constant = m.constant;
  int ie = 0, ii = 0;
  for (const Row& r : m.rows) {
    const double lo = r.Lo(), hi = r.Hi();
    if (lo == hi) {
      for (const auto& [col, v] : r.coefficients) p->CE(ie, col) += v;
      p->ce[ie++] = -lo;
      continue;
    }
    if (std::isfinite(lo)) {
      for (const auto& [col, v] : r.coefficients) p->CI(ii, col) += v;
      p->ci[ii++] = -lo;
    }
    if (std::isfinite(hi)) {
      for (const auto& [col, v] : r.coefficients) p->CI(ii, col) -= v;
      p->ci[ii++] = hi;
    }
  }
  return true;
}

}  // namespace qps
