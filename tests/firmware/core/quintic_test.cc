// quintic_test.cc: the quintic spline of firmware/core/quintic.h: boundary states, derivatives
// against finite differences, and the end states held exactly outside [0, T].
#include "firmware/core/quintic.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace fw {
namespace {

TEST(Quintic, MeetsBothBoundaryStatesAndItsDerivativesAreConsistent) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double p0 = u(rng), v0 = u(rng), a0 = u(rng), p1 = u(rng), v1 = u(rng), a1 = u(rng);
    const double T = 0.2 + std::fabs(u(rng));
    const Quintic q(p0, v0, a0, p1, v1, a1, T);
    // Just inside the ends (At holds the end states outside [0, T]).
    const QuinticSample s0 = q.At(1e-12), s1 = q.At(T - 1e-12);
    EXPECT_NEAR(s0.p, p0, 1e-9);
    EXPECT_NEAR(s0.v, v0, 1e-9);
    EXPECT_NEAR(s0.a, a0, 1e-7);  // the jerk times 1e-12 s
    EXPECT_NEAR(s1.p, p1, 1e-9);
    EXPECT_NEAR(s1.v, v1, 1e-9);
    EXPECT_NEAR(s1.a, a1, 1e-7);
    const double t = T * 0.37, h = 1e-6;
    EXPECT_NEAR((q.At(t + h).p - q.At(t - h).p) / (2 * h), q.At(t).v, 1e-6);
    EXPECT_NEAR((q.At(t + h).v - q.At(t - h).v) / (2 * h), q.At(t).a, 1e-5);
  }
}

TEST(Quintic, HoldsTheExactEndStatesOutsideItsInterval) {
  const Quintic q(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 0.5);
  for (double t : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    const QuinticSample s = q.At(t);
    EXPECT_EQ(s.p, 1.0);
    EXPECT_EQ(s.v, 2.0);
    EXPECT_EQ(s.a, 3.0);
  }
  for (double t : {0.5, 7.0}) {
    const QuinticSample s = q.At(t);
    EXPECT_EQ(s.p, 4.0);
    EXPECT_EQ(s.v, 5.0);
    EXPECT_EQ(s.a, 6.0);
  }
  EXPECT_EQ(q.duration_s(), 0.5);
}

TEST(Quintic, ANonPositiveDurationIsTheEndState) {
  for (double T : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    const Quintic hold(1, 2, 3, 4, 0, 0, T);
    EXPECT_EQ(hold.duration_s(), 0.0);
    EXPECT_EQ(hold.At(0.5).p, 4.0);
    EXPECT_EQ(hold.At(0.5).v, 0.0);
    EXPECT_EQ(hold.At(-0.5).p, 4.0);
  }
}

}  // namespace
}  // namespace fw
