// dare_test.cc: the doubling DARE solver against the scalar closed form and plain Riccati
// iteration, and its failure statuses.
#include "firmware/planner/dare.h"

#include <gtest/gtest.h>

#include <cmath>

#include "firmware/planner/lip_flywheel_model.h"
#include "firmware/planner/point_mass_model.h"
#include "firmware/planner/small_solve.h"

namespace {

// An upper bound on the spectral radius of m: rho(m) <= |m^k|^(1/k) for every k (Gelfand), here
// k = 2^20 by repeated squaring with renormalisation; it tends to rho(m) as k grows. So a bound
// below 1 proves the closed loop stable (cheaper to compile than an eigenvalue solver).
template <int N>
double SpectralRadiusBound(fw::Mat<N, N> m) {
  double log_norm = 0.0;  // log |m^(2^j)| = log_norm (m renormalised to unit norm)
  for (int j = 0; j < 20; ++j) {
    const double c = m.norm();
    if (!(c > 0.0)) return 0.0;  // nilpotent
    m /= c;
    log_norm += std::log(c);
    m = (m * m).eval();
    log_norm *= 2.0;
  }
  return std::exp((log_norm + std::log(m.norm())) / static_cast<double>(1 << 20));
}

TEST(SolveDare, ScalarMatchesClosedForm) {
  // x' = a x + b u: P solves b^2 P^2 + (r (1 - a^2) - q b^2) P - q r = 0 (positive root).
  const double a = 1.08, b = -0.03, q = 0.7, r = 2.0;
  const double qa = b * b, qb = r * (1 - a * a) - q * b * b, qc = -q * r;
  const double p_ref = (-qb + std::sqrt(qb * qb - 4 * qa * qc)) / (2 * qa);
  fw::Mat<1, 1> p, k;
  ASSERT_EQ((fw::planner::SolveDare<1, 1>(fw::Mat<1, 1>(a), fw::Mat<1, 1>(b), fw::Mat<1, 1>(q),
                                         fw::Mat<1, 1>(r), p, k)),
            fw::Status::kOk);
  EXPECT_NEAR(p(0), p_ref, 1e-9 * p_ref);
  EXPECT_NEAR(k(0), b * p_ref * a / (r + b * b * p_ref), 1e-9 * std::fabs(k(0)));
}

TEST(SolveDare, FlywheelModelMatchesRiccatiIteration) {
  fw::planner::LipFlywheelModel m;
  const auto a = m.A();
  const auto b = m.B();
  const auto q = m.DefaultQ();
  const auto r = m.DefaultR();
  fw::Mat<4, 4> p;
  fw::Mat<2, 4> k;
  ASSERT_EQ((fw::planner::SolveDare<4, 2>(a, b, q, r, p, k)), fw::Status::kOk);
  // Oracle: backward Riccati recursion from P = Q until it stops changing.
  fw::Mat<4, 4> pi = q;
  for (int i = 0; i < 200000; ++i) {
    const fw::Mat<2, 2> s = r + b.transpose() * pi * b;
    const fw::Mat<4, 4> next =
        q + a.transpose() * pi * a - a.transpose() * pi * b * s.inverse() * b.transpose() * pi * a;
    const double change = (next - pi).norm();
    pi = next;
    if (change < 1e-14 * pi.norm()) break;
  }
  EXPECT_LT((p - pi).norm(), 1e-8 * pi.norm());
  const fw::Mat<2, 4> k_ref =
      (r + b.transpose() * pi * b).inverse() * b.transpose() * pi * a;
  EXPECT_LT((k - k_ref).norm(), 1e-8 * k_ref.norm());
  // Closed loop is stable.
  EXPECT_LT(SpectralRadiusBound<4>(a - b * k), 1.0);
}

TEST(SolveDare, PointMassAtEquilibriumHasStableClosedLoop) {
  fw::planner::PointMassModel m;
  fw::planner::PointMassModel::State xd;
  fw::planner::PointMassModel::Control ud;
  m.Desired(fw::Vec2(0.0, 0.0), 0.88, xd, ud);
  fw::Mat<6, 6> fx, p;
  fw::Mat<6, 3> fu;
  fw::Mat<3, 6> k;
  m.Linearize(xd, ud, fx, fu);
  ASSERT_EQ((fw::planner::SolveDare<6, 3>(fx, fu, m.DefaultQ(), m.DefaultR(), p, k)),
            fw::Status::kOk);
  const fw::Mat<6, 6> residual = fx.transpose() * p * fx -
                                 fx.transpose() * p * fu * k + m.DefaultQ() - p;
  EXPECT_LT(residual.norm(), 1e-9 * p.norm());
  EXPECT_LT(SpectralRadiusBound<6>(fx - fu * k), 1.0);
}

TEST(SolveDare, RejectsNonFiniteAndIndefiniteR) {
  fw::Mat<1, 1> p, k;
  EXPECT_EQ((fw::planner::SolveDare<1, 1>(fw::Mat<1, 1>(NAN), fw::Mat<1, 1>(1.0),
                                         fw::Mat<1, 1>(1.0), fw::Mat<1, 1>(1.0), p, k)),
            fw::Status::kInvalidInput);
  EXPECT_EQ((fw::planner::SolveDare<1, 1>(fw::Mat<1, 1>(1.0), fw::Mat<1, 1>(1.0),
                                         fw::Mat<1, 1>(1.0), fw::Mat<1, 1>(-1.0), p, k)),
            fw::Status::kNotPositiveDefinite);
}

}  // namespace

namespace {

TEST(SolveSmall, MatchesEigenAndNeedsPivoting) {
  fw::Mat<6, 6> a = fw::Mat<6, 6>::Random();
  a(0, 0) = 0.0;  // forces a row exchange at the first column
  const fw::Mat<6, 3> b = fw::Mat<6, 3>::Random();
  fw::Mat<6, 3> x = b;
  ASSERT_TRUE((fw::planner::SolveSmall<6, 3>(a, x)));
  EXPECT_LT((a * x - b).norm(), 1e-12 * (1.0 + x.norm()));
  fw::Mat<3, 3> singular = fw::Mat<3, 3>::Ones();
  fw::Mat<3, 1> y = fw::Mat<3, 1>::Ones();
  EXPECT_FALSE((fw::planner::SolveSmall<3, 1>(singular, y)));
}

}  // namespace
