// capsule_geometry_test.cc: the thesis 3.6.2 pair list, world capsules, capsule distance against
// brute force, and the distance Jacobian row (Eq. 3.35) against central finite differences.
#include "firmware/ik/capsule_geometry.h"

#include <cmath>
#include <random>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "firmware/ik/segment_distance.h"
#include "tests/firmware/ik/ik_test_support.h"

namespace fw::ik {
namespace {

using Model = RobotModel;

TEST(CapsulePairs, ThesisListOnAtlas) {
  CapsulePairs pairs;
  ASSERT_EQ(MakeDefaultCapsulePairs(0.02, &pairs), Status::kOk);
  EXPECT_EQ(pairs.size(), 27u);
  std::set<std::string> seen;
  for (const CapsulePair& p : pairs) {
    ASSERT_GE(p.capsule_a, 0);
    ASSERT_GE(p.capsule_b, 0);
    EXPECT_EQ(p.margin_m, 0.02);
    EXPECT_NE(Model::kCapsules[static_cast<std::size_t>(p.capsule_a)].body,
              Model::kCapsules[static_cast<std::size_t>(p.capsule_b)].body);
    const std::string key = std::string(Model::kCapsules[static_cast<std::size_t>(p.capsule_a)].name) + "-" +
                            Model::kCapsules[static_cast<std::size_t>(p.capsule_b)].name;
    EXPECT_TRUE(seen.insert(key).second) << "duplicate pair " << key;
  }
  EXPECT_TRUE(seen.count("l_hand_capsule-r_hand_capsule"));
  EXPECT_TRUE(seen.count("r_hand_capsule-utorso_capsule"));
  EXPECT_TRUE(seen.count("l_hand_capsule-r_lleg_capsule"));
  EXPECT_EQ(MakeDefaultCapsulePairs(-1.0, &pairs), Status::kInvalidInput);
  EXPECT_EQ(pairs.size(), 0u);
  EXPECT_EQ(MakeDefaultCapsulePairs(std::nan(""), &pairs), Status::kInvalidInput);
  EXPECT_EQ(FindCapsule("no_such_capsule"), -1);
}

TEST(CapsuleInWorld, SegmentFollowsItsBody) {
  static RobotDynamics dyn;
  std::mt19937 rng(3);
  const ConfigVec q = test::RandomConfiguration(&rng);
  ASSERT_EQ(dyn.ComputeKinematics(q), Status::kOk);
  for (int c = 0; c < kNumCapsules; ++c) {
    const model::CapsuleInfo& info = Model::kCapsules[static_cast<std::size_t>(c)];
    WorldCapsule w;
    ASSERT_EQ(CapsuleInWorld(dyn, c, &w), Status::kOk);
    Mat3 r;
    Vec3 o;
    ASSERT_EQ(dyn.FramePlacement(info.body, &r, &o), Status::kOk);  // body frame == frame index
    EXPECT_NEAR((w.p0 - (o + r * Vec3(info.p0_m[0], info.p0_m[1], info.p0_m[2]))).norm(), 0.0, 1e-14);
    EXPECT_NEAR((w.p1 - (o + r * Vec3(info.p1_m[0], info.p1_m[1], info.p1_m[2]))).norm(), 0.0, 1e-14);
    EXPECT_EQ(w.radius_m, info.radius_m);
  }
  WorldCapsule w;
  EXPECT_EQ(CapsuleInWorld(dyn, -1, &w), Status::kOutOfRange);
  EXPECT_EQ(CapsuleInWorld(dyn, kNumCapsules, &w), Status::kOutOfRange);
}

TEST(CapsuleDistance, SurfacePointsAndSign) {
  WorldCapsule a{Vec3(0, 0, 0), Vec3(1, 0, 0), 0.1, 0};
  WorldCapsule b{Vec3(0.5, -1, 0.5), Vec3(0.5, 1, 0.5), 0.2, 1};
  PairGeometry g = CapsuleDistance(a, b);
  EXPECT_NEAR(g.distance_m, 0.5 - 0.3, 1e-15);
  EXPECT_NEAR((g.normal - Vec3::UnitZ()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((g.point_a - Vec3(0.5, 0, 0.1)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((g.point_b - Vec3(0.5, 0, 0.3)).norm(), 0.0, 1e-15);
  EXPECT_FALSE(g.degenerate);
  // Overlapping capsules: negative distance, the normal still points from a to b.
  b.p0.z() = b.p1.z() = 0.2;
  g = CapsuleDistance(a, b);
  EXPECT_NEAR(g.distance_m, -0.1, 1e-15);
  EXPECT_GT(g.normal.z(), 0.99);
  // Crossing axes: degenerate, normal from the centres.
  b.p0.z() = b.p1.z() = 0.0;
  b.p0.x() = b.p1.x() = 0.5;
  b.p0 += Vec3(0, 0, 0);
  g = CapsuleDistance(a, b);
  EXPECT_TRUE(g.degenerate);
  EXPECT_NEAR(g.normal.norm(), 1.0, 1e-15);
  EXPECT_NEAR(g.distance_m, -0.3, 1e-15);
}

// d(q) for a pair of model capsules.
double PairDistanceAt(RobotDynamics* dyn, const ConfigVec& q, const CapsulePair& p) {
  (void)dyn->ComputeKinematics(q);
  WorldCapsule a, b;
  (void)CapsuleInWorld(*dyn, p.capsule_a, &a);
  (void)CapsuleInWorld(*dyn, p.capsule_b, &b);
  return CapsuleDistance(a, b).distance_m;
}

TEST(DistanceJacobianRow, MatchesCentralDifferencesOnRandomConfigurations) {
  static RobotDynamics dyn;
  CapsulePairs pairs;
  ASSERT_EQ(MakeDefaultCapsulePairs(0.02, &pairs), Status::kOk);
  std::mt19937 rng(5);
  constexpr double kH = 1e-6;
  int checked = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 40; ++trial) {
    const ConfigVec q = test::RandomConfiguration(&rng);
    for (const CapsulePair& p : pairs) {
      ASSERT_EQ(dyn.ComputeKinematics(q), Status::kOk);
      WorldCapsule a, b;
      (void)CapsuleInWorld(dyn, p.capsule_a, &a);
      (void)CapsuleInWorld(dyn, p.capsule_b, &b);
      const PairGeometry g = CapsuleDistance(a, b);
      if (g.degenerate) continue;
      Mat<6, kNv> ja, jb;
      (void)dyn.FrameJacobian(a.body, &ja);
      (void)dyn.FrameJacobian(b.body, &jb);
      Mat<1, kNv> row;
      DistanceJacobianRow(g, ja, dyn.BodyPosition(a.body), jb, dyn.BodyPosition(b.body), &row);
      for (int i = 0; i < kNv; ++i) {
        const double fd = (PairDistanceAt(&dyn, test::Perturb(q, i, kH), p) -
                           PairDistanceAt(&dyn, test::Perturb(q, i, -kH), p)) / (2.0 * kH);
        worst = std::fmax(worst, std::fabs(fd - row(0, i)));
        ASSERT_NEAR(fd, row(0, i), 2e-6) << "pair " << Model::kCapsules[static_cast<std::size_t>(p.capsule_a)].name
                                         << "-" << Model::kCapsules[static_cast<std::size_t>(p.capsule_b)].name
                                         << " velocity " << i << " trial " << trial;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
  EXPECT_LT(worst, 2e-6);
}

// The closed-form capsule distance equals a brute-force one: segment brute force (two nested
// dense samples) minus the radii, at random robot configurations.
TEST(CapsuleDistance, MatchesDenseSamplingOnTheRobot) {
  static RobotDynamics dyn;
  CapsulePairs pairs;
  ASSERT_EQ(MakeDefaultCapsulePairs(0.02, &pairs), Status::kOk);
  std::mt19937 rng(9);
  for (int trial = 0; trial < 5; ++trial) {
    const ConfigVec q = test::RandomConfiguration(&rng);
    ASSERT_EQ(dyn.ComputeKinematics(q), Status::kOk);
    for (const CapsulePair& p : pairs) {
      WorldCapsule a, b;
      (void)CapsuleInWorld(dyn, p.capsule_a, &a);
      (void)CapsuleInWorld(dyn, p.capsule_b, &b);
      double best = kInfinity;
      constexpr int kN = 400;
      for (int i = 0; i <= kN; ++i) {
        const Vec3 pa = a.p0 + (static_cast<double>(i) / kN) * (a.p1 - a.p0);
        for (int k = 0; k <= kN; ++k) {
          const Vec3 pb = b.p0 + (static_cast<double>(k) / kN) * (b.p1 - b.p0);
          best = std::fmin(best, (pa - pb).norm());
        }
      }
      const double sampled = best - a.radius_m - b.radius_m;
      const double exact = CapsuleDistance(a, b).distance_m;
      // Sampling overestimates by at most the grid spacing (segments <= 0.3 m: 0.75 mm).
      EXPECT_LE(exact, sampled + 1e-12);
      EXPECT_GE(exact, sampled - 1e-3);
    }
  }
}

}  // namespace
}  // namespace fw::ik
