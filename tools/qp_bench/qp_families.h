// qp_families.h: the fixed-seed benchmark problem families of issue 4 and a QPS writer for them.
//
// Family (a): whole-body ID shape, 48 variables, 6 equalities, 90 inequalities (a random
// stand-in until the ID QP exists). Family (b): the TSID benchmark size, 60 variables, 36
// equalities, 40 inequalities. G = A'A + 1e-3 I with A 2n x n Gaussian (a least-squares cost as
// the controllers build it), rows Gaussian, constraints feasible at a random point with
// exponential slack, g Gaussian * 10 so that a good share of the inequalities is active.
#pragma once

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <Eigen/Dense>

#include "firmware/qp/qp_problem.h"

namespace qp_bench {

template <int NV, int NE, int NI>
void MakeFamilyProblem(std::uint64_t seed, fw::qp::Problem<NV, NE, NI>* p) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  std::exponential_distribution<double> E(1.0);
  p->Clear(NV, NE, NI);
  Eigen::Matrix<double, 2 * NV, NV> A;
  for (int i = 0; i < 2 * NV; ++i)
    for (int j = 0; j < NV; ++j) A(i, j) = N(rng);
  p->G = A.transpose() * A / (2.0 * NV) + 1e-3 * fw::Mat<NV, NV>::Identity();
  fw::Vec<NV> x0;
  for (int j = 0; j < NV; ++j) x0[j] = N(rng);
  for (int j = 0; j < NV; ++j) p->g[j] = 10.0 * N(rng);
  for (int i = 0; i < NE; ++i) {
    for (int j = 0; j < NV; ++j) p->CE(i, j) = N(rng);
    p->ce[i] = -p->CE.row(i).dot(x0);
  }
  for (int i = 0; i < NI; ++i) {
    for (int j = 0; j < NV; ++j) p->CI(i, j) = N(rng);
    p->ci[i] = -p->CI.row(i).dot(x0) + E(rng);
  }
}

// Small relative change of every coefficient (all_data) or of g, ce, ci only: one control tick.
template <int NV, int NE, int NI>
void NextTick(std::mt19937_64& rng, double eps, bool all_data, fw::qp::Problem<NV, NE, NI>* p) {
  std::normal_distribution<double> N(0.0, 1.0);
  for (int j = 0; j < NV; ++j) p->g[j] += eps * 10.0 * N(rng);
  for (int i = 0; i < NE; ++i) p->ce[i] += eps * N(rng);
  for (int i = 0; i < NI; ++i) p->ci[i] += eps * N(rng);
  if (!all_data) return;
  for (int j = 0; j < NV; ++j) {
    const double d = eps * N(rng) * p->G(j, j);
    p->G(j, j) += std::abs(d);  // stays positive definite
  }
  for (int i = 0; i < NE; ++i)
    for (int j = 0; j < NV; ++j) p->CE(i, j) += eps * N(rng);
  for (int i = 0; i < NI; ++i)
    for (int j = 0; j < NV; ++j) p->CI(i, j) += eps * N(rng);
}

// Writes a problem as a QPS file (E rows for CE, G rows for CI, QUADOBJ lower triangle), so
// another solver can be run on exactly the same data. Returns false when the file cannot be made.
template <int NV, int NE, int NI>
bool WriteQps(const std::string& path, const std::string& name, const fw::qp::Problem<NV, NE, NI>& p) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  std::fprintf(f, "NAME          %s\nROWS\n N  OBJ\n", name.c_str());
  for (int i = 0; i < p.me; ++i) std::fprintf(f, " E  E%d\n", i);
  for (int i = 0; i < p.mi; ++i) std::fprintf(f, " G  I%d\n", i);
  std::fprintf(f, "COLUMNS\n");
  for (int j = 0; j < p.n; ++j) {
    std::fprintf(f, "    X%d OBJ %.17g\n", j, p.g[j]);
    for (int i = 0; i < p.me; ++i) std::fprintf(f, "    X%d E%d %.17g\n", j, i, p.CE(i, j));
    for (int i = 0; i < p.mi; ++i) std::fprintf(f, "    X%d I%d %.17g\n", j, i, p.CI(i, j));
  }
  std::fprintf(f, "RHS\n");
  for (int i = 0; i < p.me; ++i) std::fprintf(f, "    RHS E%d %.17g\n", i, -p.ce[i]);
  for (int i = 0; i < p.mi; ++i) std::fprintf(f, "    RHS I%d %.17g\n", i, -p.ci[i]);
  std::fprintf(f, "BOUNDS\n");
  for (int j = 0; j < p.n; ++j) {
    const bool lo = std::isfinite(p.lower[j]), up = std::isfinite(p.upper[j]);
    if (!lo && !up) std::fprintf(f, " FR BND X%d\n", j);
    if (lo) std::fprintf(f, " LO BND X%d %.17g\n", j, p.lower[j]);
    if (!lo && up) std::fprintf(f, " MI BND X%d\n", j);
    if (up) std::fprintf(f, " UP BND X%d %.17g\n", j, p.upper[j]);
  }
  std::fprintf(f, "QUADOBJ\n");
  for (int j = 0; j < p.n; ++j)
    for (int i = j; i < p.n; ++i)
      if (p.G(i, j) != 0.0) std::fprintf(f, "    X%d X%d %.17g\n", j, i, p.G(i, j));
  std::fprintf(f, "ENDATA\n");
  return std::fclose(f) == 0;
}

}  // namespace qp_bench
