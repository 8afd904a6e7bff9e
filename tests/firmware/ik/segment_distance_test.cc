// segment_distance_test.cc: closest points of two segments against a brute-force minimisation,
// closed forms, degenerate and parallel cases.
#include "firmware/ik/segment_distance.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace fw::ik {
namespace {

// Brute force: for fixed s the best t is the clamped projection, so min over s of a 1-D
// function sampled on 2001 points and refined by golden-section search around the best sample.
double BruteForceDistance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  const Vec3 w = q1 - q0;
  auto dist_at = [&](double s) {
    const Vec3 p = p0 + s * (p1 - p0);
    double t = w.squaredNorm() > 0.0 ? (p - q0).dot(w) / w.squaredNorm() : 0.0;
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    return (p - (q0 + t * w)).norm();
  };
  constexpr int kSamples = 2000;
  int best = 0;
  double best_d = dist_at(0.0);
  for (int i = 1; i <= kSamples; ++i) {
    const double d = dist_at(static_cast<double>(i) / kSamples);
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  double lo = std::fmax(0.0, (best - 1.0) / kSamples), hi = std::fmin(1.0, (best + 1.0) / kSamples);
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 100; ++it) {
    const double a = hi - phi * (hi - lo), b = lo + phi * (hi - lo);
    if (dist_at(a) < dist_at(b)) hi = b; else lo = a;
  }
  return std::fmin(best_d, dist_at(0.5 * (lo + hi)));
}

TEST(SegmentDistance, MatchesBruteForceOnRandomSegments) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto rv = [&] { return Vec3(u(rng), u(rng), u(rng)); };
  double worst = 0.0;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p0 = rv(), p1 = rv(), q0 = rv(), q1 = rv();
    const SegmentClosest c = ClosestPointsOfSegments(p0, p1, q0, q1);
    const double bf = BruteForceDistance(p0, p1, q0, q1);
    worst = std::fmax(worst, std::fabs(c.distance - bf));
    // Reported points lie on the segments at the reported parameters and give the distance.
    ASSERT_GE(c.s, 0.0);
    ASSERT_LE(c.s, 1.0);
    ASSERT_GE(c.t, 0.0);
    ASSERT_LE(c.t, 1.0);
    ASSERT_NEAR((c.point_p - (p0 + c.s * (p1 - p0))).norm(), 0.0, 1e-15);
    ASSERT_NEAR((c.point_q - (q0 + c.t * (q1 - q0))).norm(), 0.0, 1e-15);
    ASSERT_NEAR((c.point_p - c.point_q).norm(), c.distance, 1e-15);
    ASSERT_LE(c.distance, bf + 1e-12) << "closed form worse than brute force, case " << i;
  }
  EXPECT_LT(worst, 1e-9);  // brute force converges to ~1e-10
}

TEST(SegmentDistance, ClosedFormCases) {
  // Crossing perpendicular segments 0.3 apart.
  SegmentClosest c = ClosestPointsOfSegments(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, -1, 0.3), Vec3(0, 1, 0.3));
  EXPECT_NEAR(c.distance, 0.3, 1e-15);
  EXPECT_NEAR(c.s, 0.5, 1e-15);
  EXPECT_NEAR(c.t, 0.5, 1e-15);
  // End point to end point.
  c = ClosestPointsOfSegments(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 1, 0), Vec3(3, 1, 0));
  EXPECT_NEAR(c.distance, std::sqrt(2.0), 1e-15);
  EXPECT_EQ(c.s, 1.0);
  EXPECT_EQ(c.t, 0.0);
  // Parallel, overlapping: distance is the offset.
  c = ClosestPointsOfSegments(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 0.2, 0), Vec3(1.5, 0.2, 0));
  EXPECT_NEAR(c.distance, 0.2, 1e-15);
  // Parallel, disjoint along the axis.
  c = ClosestPointsOfSegments(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0.1, 0), Vec3(3, 0.1, 0));
  EXPECT_NEAR(c.distance, std::sqrt(1.0 + 0.01), 1e-15);
  // Point against segment, and point against point.
  c = ClosestPointsOfSegments(Vec3(0.5, 0.4, 0), Vec3(0.5, 0.4, 0), Vec3(0, 0, 0), Vec3(1, 0, 0));
  EXPECT_NEAR(c.distance, 0.4, 1e-15);
  EXPECT_NEAR(c.t, 0.5, 1e-15);
  c = ClosestPointsOfSegments(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.25, 0, 0.1), Vec3(0.25, 0, 0.1));
  EXPECT_NEAR(c.distance, 0.1, 1e-15);
  EXPECT_NEAR(c.s, 0.25, 1e-15);
  c = ClosestPointsOfSegments(Vec3(1, 2, 3), Vec3(1, 2, 3), Vec3(1, 2, 4), Vec3(1, 2, 4));
  EXPECT_NEAR(c.distance, 1.0, 1e-15);
  // Intersecting segments.
  c = ClosestPointsOfSegments(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(0, 1, 0));
  EXPECT_EQ(c.distance, 0.0);
}

TEST(SegmentDistance, SymmetricInItsArguments) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto rv = [&] { return Vec3(u(rng), u(rng), u(rng)); };
  for (int i = 0; i < 500; ++i) {
    const Vec3 p0 = rv(), p1 = rv(), q0 = rv(), q1 = rv();
    EXPECT_NEAR(ClosestPointsOfSegments(p0, p1, q0, q1).distance, ClosestPointsOfSegments(q0, q1, p0, p1).distance,
                1e-14);
    EXPECT_NEAR(ClosestPointsOfSegments(p0, p1, q0, q1).distance, ClosestPointsOfSegments(p1, p0, q1, q0).distance,
                1e-14);
  }
}

}  // namespace
}  // namespace fw::ik
