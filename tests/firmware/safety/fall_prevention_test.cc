// fall_prevention_test.cc: the support hull (against brute-force point-in-polygon and distance),
// the corrected capture point against closed forms, the latch, confirmation and reset, and bad
// input.
#include "firmware/safety/fall_prevention.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace fw::safety {
namespace {

TEST(SupportHull, TwoFeetRectanglesGiveTheirConvexHull) {
  // Two feet of 0.26 x 0.134 m, centres at y = +-0.11: hull = the outer rectangle.
  Vec2 pts[8];
  int n = 0;
  for (double yc : {0.11, -0.11}) {
    for (double x : {-0.13, 0.13}) {
      for (double dy : {-0.067, 0.067}) pts[n++] = Vec2(x, yc + dy);
    }
  }
  SupportHull h;
  ASSERT_EQ(ConvexHull(pts, n, &h), Status::kOk);
  EXPECT_EQ(h.size, 4);
  EXPECT_NEAR(SignedDistance(h, Vec2(0.0, 0.0)), 0.13, 1e-15);       // nearest edge: front/back
  EXPECT_NEAR(SignedDistance(h, Vec2(0.1, 0.15)), 0.177 - 0.15, 1e-15);
  EXPECT_NEAR(SignedDistance(h, Vec2(0.2, 0.0)), -0.07, 1e-15);
  EXPECT_NEAR(SignedDistance(h, Vec2(0.16, 0.217)), -0.05, 1e-15);   // outside a corner: 3-4-5
  // Counter-clockwise.
  double area2 = 0.0;
  for (int i = 0; i < h.size; ++i) {
    const Vec2& a = h.vertex[static_cast<std::size_t>(i)];
    const Vec2& b = h.vertex[static_cast<std::size_t>((i + 1) % h.size)];
    area2 += a.x() * b.y() - b.x() * a.y();
  }
  EXPECT_NEAR(area2, 2.0 * 0.26 * 0.354, 1e-12);
}

// Brute force: p is inside iff it is inside some triangle of any three input points; the
// distance to the hull outside equals the distance to the nearest point of those triangles.
TEST(SupportHull, MatchesBruteForceOnRandomPointSets) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 3 + static_cast<int>(rng() % 14);
    Vec2 pts[kMaxSupportPoints];
    for (int i = 0; i < n; ++i) pts[i] = Vec2(u(rng), u(rng));
    SupportHull h;
    ASSERT_EQ(ConvexHull(pts, n, &h), Status::kOk);
    ASSERT_GE(h.size, 3);
    // Every input point is inside or on the hull; every vertex is an input point.
    for (int i = 0; i < n; ++i) EXPECT_GE(SignedDistance(h, pts[i]), -1e-12);
    for (int v = 0; v < h.size; ++v) {
      bool found = false;
      for (int i = 0; i < n; ++i) found = found || pts[i] == h.vertex[static_cast<std::size_t>(v)];
      EXPECT_TRUE(found);
    }
    for (int k = 0; k < 20; ++k) {
      const Vec2 p(u(rng) * 1.5, u(rng) * 1.5);
      bool inside = false;
      for (int a = 0; a < n && !inside; ++a)
        for (int b = a + 1; b < n && !inside; ++b)
          for (int c = b + 1; c < n && !inside; ++c) {
            auto cr = [](const Vec2& o, const Vec2& x, const Vec2& y) {
              return (x - o).x() * (y - o).y() - (x - o).y() * (y - o).x();
            };
            const double d1 = cr(pts[a], pts[b], p), d2 = cr(pts[b], pts[c], p), d3 = cr(pts[c], pts[a], p);
            inside = (d1 >= 0 && d2 >= 0 && d3 >= 0) || (d1 <= 0 && d2 <= 0 && d3 <= 0);
          }
      const double d = SignedDistance(h, p);
      if (std::fabs(d) > 1e-9) {
        EXPECT_EQ(d > 0.0, inside) << "trial " << trial;
      }
    }
  }
}

TEST(SupportHull, DegenerateAndBadInput) {
  SupportHull h;
  Vec2 one[1] = {Vec2(1, 2)};
  ASSERT_EQ(ConvexHull(one, 1, &h), Status::kOk);
  EXPECT_EQ(h.size, 1);
  EXPECT_NEAR(SignedDistance(h, Vec2(1, 3)), -1.0, 1e-15);
  EXPECT_LE(SignedDistance(h, Vec2(1, 2)), 0.0);
  Vec2 seg[3] = {Vec2(0, 0), Vec2(1, 0), Vec2(0.5, 0)};
  ASSERT_EQ(ConvexHull(seg, 3, &h), Status::kOk);
  EXPECT_EQ(h.size, 2);
  EXPECT_NEAR(SignedDistance(h, Vec2(0.5, 0.2)), -0.2, 1e-15);
  Vec2 same[3] = {Vec2(1, 1), Vec2(1, 1), Vec2(1, 1)};
  ASSERT_EQ(ConvexHull(same, 3, &h), Status::kOk);
  EXPECT_EQ(h.size, 1);
  EXPECT_EQ(ConvexHull(one, 0, &h), Status::kInvalidInput);
  EXPECT_EQ(ConvexHull(one, kMaxSupportPoints + 1, &h), Status::kInvalidInput);
  Vec2 bad[2] = {Vec2(0, 0), Vec2(std::nan(""), 0)};
  EXPECT_EQ(ConvexHull(bad, 2, &h), Status::kInvalidInput);
  EXPECT_EQ(h.size, 0);
  EXPECT_EQ(SignedDistance(h, Vec2(0, 0)), -std::numeric_limits<double>::infinity());
}

FallInput StandingInput() {
  FallInput in;
  in.com_m = Vec3(0.0, 0.0, 0.9);
  in.lipm_height_m = 0.9;
  int n = 0;
  for (double yc : {0.11, -0.11})
    for (double x : {-0.13, 0.13})
      for (double dy : {-0.067, 0.067}) in.support_points[static_cast<std::size_t>(n++)] = Vec2(x, yc + dy);
  in.num_support_points = n;
  return in;
}

TEST(FallPrevention, CorrectedCapturePointClosedForm) {
  FallPrevention fp;
  ASSERT_EQ(fp.Configure(FallPreventionConfig{}), Status::kOk);
  FallInput in = StandingInput();
  in.com_vel_mps = Vec3(0.2, -0.1, 0.0);
  in.com_offset_m = Vec2(0.01, 0.02);
  FallCheck c;
  ASSERT_EQ(fp.Check(in, &c), Status::kOk);
  const double omega = std::sqrt(9.81 / 0.9);
  EXPECT_NEAR(c.omega_per_s, omega, 1e-15);
  EXPECT_NEAR(c.capture_point_m.x(), 0.2 / omega, 1e-15);
  EXPECT_NEAR(c.capture_point_m.y(), -0.1 / omega, 1e-15);
  EXPECT_NEAR(c.corrected_capture_point_m.x(), 0.2 / omega + 0.01, 1e-15);
  EXPECT_NEAR(c.corrected_capture_point_m.y(), -0.1 / omega + 0.02, 1e-15);
  EXPECT_NEAR(c.ccp_distance_m, 0.13 - (0.2 / omega + 0.01), 1e-15);
  EXPECT_FALSE(c.near_fall);
  EXPECT_FALSE(c.triggered);
}

TEST(FallPrevention, LatchesAfterConfirmationAndHoldsUntilReset) {
  FallPreventionConfig cfg;
  cfg.confirm_ticks = 3;
  cfg.margin_m = 0.02;
  FallPrevention fp;
  ASSERT_EQ(fp.Configure(cfg), Status::kOk);
  FallInput in = StandingInput();
  FallCheck c;
  // The CCP 1.5 cm inside the front edge: near fall, confirmed on the third tick.
  in.com_offset_m = Vec2(0.115, 0.0);
  for (int k = 0; k < 3; ++k) {
    in.t_s = 0.001 * k;
    ASSERT_EQ(fp.Check(in, &c), Status::kOk);
    EXPECT_TRUE(c.near_fall);
    EXPECT_EQ(c.triggered, k == 2);
  }
  EXPECT_DOUBLE_EQ(c.trigger_t_s, 0.002);
  // Back in the middle: still latched.
  in.com_offset_m = Vec2::Zero();
  ASSERT_EQ(fp.Check(in, &c), Status::kOk);
  EXPECT_FALSE(c.near_fall);
  EXPECT_TRUE(c.triggered);
  fp.Reset();
  ASSERT_EQ(fp.Check(in, &c), Status::kOk);
  EXPECT_FALSE(c.triggered);
  // Two near-fall ticks separated by a safe one never latch.
  in.com_offset_m = Vec2(0.2, 0.0);
  (void)fp.Check(in, &c);
  (void)fp.Check(in, &c);
  in.com_offset_m = Vec2::Zero();
  (void)fp.Check(in, &c);
  in.com_offset_m = Vec2(0.2, 0.0);
  (void)fp.Check(in, &c);
  (void)fp.Check(in, &c);
  EXPECT_FALSE(c.triggered);
  // A velocity towards the back edge alone (capture point, no offset) triggers too.
  fp.Reset();
  in.com_offset_m = Vec2::Zero();
  in.com_vel_mps = Vec3(-0.4, 0.0, 0.0);  // x / omega = -0.121: 9 mm from the back edge
  for (int k = 0; k < 3; ++k) (void)fp.Check(in, &c);
  EXPECT_TRUE(c.triggered);
}

TEST(FallPrevention, NoSupportIsANearFallAndBadInputChangesNothing) {
  FallPreventionConfig cfg;
  cfg.confirm_ticks = 1;
  FallPrevention fp;
  FallCheck c;
  EXPECT_EQ(fp.Check(StandingInput(), &c), Status::kNotReady);
  ASSERT_EQ(fp.Configure(cfg), Status::kOk);
  FallInput in = StandingInput();
  in.com_vel_mps.x() = std::nan("");
  EXPECT_EQ(fp.Check(in, &c), Status::kInvalidInput);
  EXPECT_FALSE(c.triggered);
  in = StandingInput();
  in.num_support_points = -1;
  EXPECT_EQ(fp.Check(in, &c), Status::kInvalidInput);
  in.num_support_points = kMaxSupportPoints + 1;
  EXPECT_EQ(fp.Check(in, &c), Status::kInvalidInput);
  in = StandingInput();
  in.num_support_points = 0;
  ASSERT_EQ(fp.Check(in, &c), Status::kOk);
  EXPECT_TRUE(c.triggered);
  FallPreventionConfig bad;
  bad.confirm_ticks = 0;
  EXPECT_EQ(fp.Configure(bad), Status::kInvalidInput);
  bad = FallPreventionConfig{};
  bad.margin_m = std::nan("");
  EXPECT_EQ(ValidateFallPreventionConfig(bad), Status::kInvalidInput);
}

}  // namespace
}  // namespace fw::safety
