// capsule_geometry.cc: world capsules, the thesis 3.6.2 pair list, capsule distance and its row.
#include "firmware/ik/capsule_geometry.h"

#include <cmath>
#include <string_view>

#include "firmware/ik/segment_distance.h"

namespace fw::ik {
namespace {

// Thesis 3.6.2, "we only consider these pairs", with each limb mapped to the model's capsules.
struct PairNames {
  const char* a;
  const char* b;
};
constexpr PairNames kThesisPairs[] = {
    // left and right hand
    {"l_hand_capsule", "r_hand_capsule"},
    // left and right forearm
    {"l_larm_capsule", "r_larm_capsule"},
    {"l_larm_capsule", "r_ufarm_capsule"},
    {"l_ufarm_capsule", "r_larm_capsule"},
    {"l_ufarm_capsule", "r_ufarm_capsule"},
    // left (right) forearm and pelvis
    {"l_larm_capsule", "pelvis_capsule"},
    {"l_ufarm_capsule", "pelvis_capsule"},
    {"r_larm_capsule", "pelvis_capsule"},
    {"r_ufarm_capsule", "pelvis_capsule"},
    // left (right) hand and right (left) forearm
    {"l_hand_capsule", "r_larm_capsule"},
    {"l_hand_capsule", "r_ufarm_capsule"},
    {"r_hand_capsule", "l_larm_capsule"},
    {"r_hand_capsule", "l_ufarm_capsule"},
    // left (right) hand and torso
    {"l_hand_capsule", "utorso_capsule"},
    {"l_hand_capsule", "utorso_shoulder_capsule"},
    {"r_hand_capsule", "utorso_capsule"},
    {"r_hand_capsule", "utorso_shoulder_capsule"},
    // left (right) hand and pelvis
    {"l_hand_capsule", "pelvis_capsule"},
    {"r_hand_capsule", "pelvis_capsule"},
    // hands and both thighs
    {"l_hand_capsule", "l_uleg_capsule"},
    {"l_hand_capsule", "r_uleg_capsule"},
    {"r_hand_capsule", "r_uleg_capsule"},
    {"r_hand_capsule", "l_uleg_capsule"},
    // hands and both shins
    {"l_hand_capsule", "l_lleg_capsule"},
    {"l_hand_capsule", "r_lleg_capsule"},
    {"r_hand_capsule", "r_lleg_capsule"},
    {"r_hand_capsule", "l_lleg_capsule"},
};
static_assert(sizeof(kThesisPairs) / sizeof(kThesisPairs[0]) <= kMaxCollisionPairs);

}  // namespace

int FindCapsule(const char* name) {
  for (int i = 0; i < kNumCapsules; ++i) {
    if (std::string_view(name) == RobotModel::kCapsules[static_cast<std::size_t>(i)].name) return i;
  }
  return -1;
}

Status MakeDefaultCapsulePairs(double margin_m, CapsulePairs* pairs) {
  pairs->Clear();
  if (!std::isfinite(margin_m) || margin_m < 0.0) return Status::kInvalidInput;
  for (const PairNames& p : kThesisPairs) {
    const int a = FindCapsule(p.a);
    const int b = FindCapsule(p.b);
    if (a < 0 || b < 0) continue;
    IgnoreStatus(pairs->PushBack(CapsulePair{a, b, margin_m}), "fits: static_assert above");
  }
  return Status::kOk;
}

Status CapsuleInWorld(const RobotDynamics& dyn, int capsule, WorldCapsule* out) {
  if (capsule < 0 || capsule >= kNumCapsules) {
    *out = WorldCapsule{};
    return Status::kOutOfRange;
  }
  const model::CapsuleInfo& c = RobotModel::kCapsules[static_cast<std::size_t>(capsule)];
  const Mat3& r = dyn.BodyRotation(c.body);
  const Vec3 o = dyn.BodyPosition(c.body);
  out->p0 = o + r * Vec3(c.p0_m[0], c.p0_m[1], c.p0_m[2]);
  out->p1 = o + r * Vec3(c.p1_m[0], c.p1_m[1], c.p1_m[2]);
  out->radius_m = c.radius_m;
  out->body = c.body;
  return Status::kOk;
}

namespace {

// Geometry of the witness pair s_a (on a's axis), s_b (on b's axis).
PairGeometry FromAxisPoints(const WorldCapsule& a, const WorldCapsule& b, const Vec3& sa, const Vec3& sb) {
  PairGeometry g;
  // Below 1 um between the axes the direction of s_b - s_a carries no information.
  constexpr double kTouch_m = 1e-6;
  const double dist = (sb - sa).norm();
  if (dist > kTouch_m) {
    g.normal = (sb - sa) / dist;
  } else {
    g.degenerate = true;
    const Vec3 d = 0.5 * (b.p0 + b.p1) - 0.5 * (a.p0 + a.p1);
    const double n = d.norm();
    g.normal = n > kTouch_m ? Vec3(d / n) : Vec3::UnitZ();
  }
  g.axis_point_a = sa;
  g.axis_point_b = sb;
  g.point_a = sa + a.radius_m * g.normal;
  g.point_b = sb - b.radius_m * g.normal;
  g.distance_m = dist - a.radius_m - b.radius_m;
  return g;
}

}  // namespace

PairGeometry CapsuleDistance(const WorldCapsule& a, const WorldCapsule& b) {
  const SegmentClosest sc = ClosestPointsOfSegments(a.p0, a.p1, b.p0, b.p1);
  return FromAxisPoints(a, b, sc.point_p, sc.point_q);
}

bool SecondWitness(const WorldCapsule& a, const WorldCapsule& b, const PairGeometry& first, PairGeometry* out) {
  const Vec3 u = a.p1 - a.p0;
  const Vec3 w = b.p1 - b.p0;
  const double uw = u.norm() * w.norm();
  if (!(uw > 0.0) || u.cross(w).norm() > std::sin(kParallelAngle_rad) * uw) return false;
  // Candidates: each end point of one segment with its closest point on the other.
  Vec3 best_a = first.axis_point_a, best_b = first.axis_point_b;
  double best_sep = -1.0;
  auto consider = [&](const Vec3& sa, const Vec3& sb) {
    const double sep = (0.5 * (sa + sb) - 0.5 * (first.axis_point_a + first.axis_point_b)).norm();
    if (sep > best_sep) {
      best_sep = sep;
      best_a = sa;
      best_b = sb;
    }
  };
  for (const Vec3* pa : {&a.p0, &a.p1}) consider(*pa, ClosestPointsOfSegments(*pa, *pa, b.p0, b.p1).point_q);
  for (const Vec3* pb : {&b.p0, &b.p1}) consider(ClosestPointsOfSegments(a.p0, a.p1, *pb, *pb).point_p, *pb);
  *out = FromAxisPoints(a, b, best_a, best_b);
  return true;
}

void DistanceJacobianRow(const PairGeometry& g, const Mat<6, kNv>& jac_body_a, const Vec3& origin_a,
                         const Mat<6, kNv>& jac_body_b, const Vec3& origin_b, Mat<1, kNv>* row) {
  // Velocity of a body point p: v_o + w x (p - o), so n'v_p = n'J_lin v + ((p - o) x n)' J_ang v.
  const Vec3& n = g.normal;
  const Vec3 ma = (g.point_a - origin_a).cross(n);
  const Vec3 mb = (g.point_b - origin_b).cross(n);
  row->noalias() = n.transpose() * jac_body_b.topRows<3>();
  row->noalias() += mb.transpose() * jac_body_b.bottomRows<3>();
  row->noalias() -= n.transpose() * jac_body_a.topRows<3>();
  row->noalias() -= ma.transpose() * jac_body_a.bottomRows<3>();
}

}  // namespace fw::ik
