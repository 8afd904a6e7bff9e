// capsule_geometry.h: the robot's collision capsules in the world, the checked capsule pairs of
// thesis 3.6.2, their distances and the distance Jacobians of Eq. 3.35.
//
// A capsule is the set of points within radius_m of a segment fixed on a body (generated from the
// URDF's capsule collisions into RobotModel::kCapsules). For two capsules a, b with segment
// closest points s_a, s_b (segment_distance.h), the unit normal n = (s_b - s_a) / |s_b - s_a| is
// Z_a of Eq. 3.34, the closest surface points are c_a = s_a + r_a n, c_b = s_b - r_b n, and the
// signed surface distance is d = |s_b - s_a| - r_a - r_b (negative when they overlap). Only the
// Z row of Eq. 3.35 is needed: d(q + qd dt) ~ d + n'(J_b - J_a) qd dt, with J_a, J_b the point
// Jacobians at c_a, c_b (any point on the normal line gives the same row, since the angular
// velocity terms are orthogonal to n). Eq. 3.36 keeps d + n'(J_b - J_a) qd dt >= epsilon.
#pragma once

#include <array>

#include "firmware/core/fixed_vector.h"
#include "hal/status.h"
#include "firmware/core/types.h"
#include "firmware/model/robot.h"

namespace fw::ik {

inline constexpr int kNv = RobotModel::kNv;
inline constexpr int kNumCapsules = RobotModel::kNumCapsules;
// Capacity of the checked pair list (the thesis list on Atlas has 27 pairs).
inline constexpr int kMaxCollisionPairs = 32;

// One checked pair: capsule indices into RobotModel::kCapsules and the margin epsilon of
// Eq. 3.36 (m): the IK keeps their surface distance at or above it.
struct CapsulePair {
  int capsule_a = -1;
  int capsule_b = -1;
  double margin_m = 0.0;
};
using CapsulePairs = FixedVector<CapsulePair, static_cast<std::size_t>(kMaxCollisionPairs)>;

// Index of the capsule called `name` in RobotModel::kCapsules, or -1.
int FindCapsule(const char* name);

// The pairs of thesis 3.6.2 (hands, forearms, torso, pelvis, thighs, shins), named by the
// model's capsules: forearm = {l,r}_larm_capsule and {l,r}_ufarm_capsule, torso =
// utorso_capsule and utorso_shoulder_capsule, thigh = *_uleg_capsule, shin = *_lleg_capsule.
// Pairs whose capsules the model lacks are left out (another robot); every pair gets margin_m.
// kOk, or kInvalidInput for a negative or non-finite margin (pairs empty).
Status MakeDefaultCapsulePairs(double margin_m, CapsulePairs* pairs);

// A capsule in world coordinates.
struct WorldCapsule {
  Vec3 p0 = Vec3::Zero();  // segment end points, world, m
  Vec3 p1 = Vec3::Zero();
  double radius_m = 0.0;
  int body = 0;            // model body the capsule is fixed on
};

// Capsule `capsule` at dyn's configuration (after dyn.ComputeKinematics). kOutOfRange for a bad
// index (out zeroed).
Status CapsuleInWorld(const RobotDynamics& dyn, int capsule, WorldCapsule* out);

// Distance between two capsules and what Eq. 3.34-3.35 need.
struct PairGeometry {
  double distance_m = 0.0;      // signed surface distance d (negative: overlapping)
  Vec3 normal = Vec3::UnitZ();  // Z_a: unit, from capsule a towards capsule b
  Vec3 point_a = Vec3::Zero();  // c_a, world
  Vec3 point_b = Vec3::Zero();  // c_b, world
  bool degenerate = false;      // the segments touch: normal taken from the capsule centres
  Vec3 axis_point_a = Vec3::Zero();  // the witness points on the segments (s_a, s_b)
  Vec3 axis_point_b = Vec3::Zero();
};

// Closed-form distance of two world capsules. When the segments intersect the normal is the
// direction between the segment midpoints (or world z if those coincide), flagged degenerate.
PairGeometry CapsuleDistance(const WorldCapsule& a, const WorldCapsule& b);

// The second witness of a nearly parallel pair. The distance of two capsules is the minimum of
// smooth pieces; when the axes are nearly parallel (angle below kParallelAngle_rad) the closest
// points jump from one end to the other as the capsules tilt, so a single Eq. 3.35 row lets the
// far end approach unchecked (measured: 0.3 mm below the margin in one tick with the hands side
// by side). The second witness is the end point (of either segment) whose closest point on the
// other segment lies farthest along the axes from the first witness; its row keeps that end
// apart too. Returns false (out untouched) when the axes are not nearly parallel.
inline constexpr double kParallelAngle_rad = 0.5;
bool SecondWitness(const WorldCapsule& a, const WorldCapsule& b, const PairGeometry& first, PairGeometry* out);

// Row of Eq. 3.35: d_dot = row * v for the generalised velocity v (model convention), i.e.
// row = n'(J_b(c_b) - J_a(c_a)). jac_body_a, jac_body_b are the frame Jacobians of the two
// bodies' own frames (RobotDynamics::FrameJacobian with the body index), origin_a/b the bodies'
// world origins.
void DistanceJacobianRow(const PairGeometry& g, const Mat<6, kNv>& jac_body_a, const Vec3& origin_a,
                         const Mat<6, kNv>& jac_body_b, const Vec3& origin_b, Mat<1, kNv>* row);

}  // namespace fw::ik
