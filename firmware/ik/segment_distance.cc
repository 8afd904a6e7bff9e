// segment_distance.cc: closest points between two segments (closed form on the unit square).
#include "firmware/ik/segment_distance.h"

namespace fw::ik {
namespace {

// Squared lengths below this (m^2 for metre inputs) make a segment a point.
constexpr double kDegenerate = 1e-18;

double Clamp01(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }

}  // namespace

SegmentClosest ClosestPointsOfSegments(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  // f(s, t) = |r + s u - t w|^2 with r = p0 - q0, u = p1 - p0, w = q1 - q0:
  //   df/ds = 0: a s - b t + c = 0,   df/dt = 0: -b s + e t - f = 0
  // with a = u.u, b = u.w, c = u.r, e = w.w, f = w.r.
  const Vec3 u = p1 - p0;
  const Vec3 w = q1 - q0;
  const Vec3 r = p0 - q0;
  const double a = u.squaredNorm();
  const double e = w.squaredNorm();
  const double c = u.dot(r);
  const double f = w.dot(r);
  double s = 0.0;
  double t = 0.0;
  if (a <= kDegenerate && e <= kDegenerate) {
    s = 0.0;
    t = 0.0;
  } else if (a <= kDegenerate) {
    s = 0.0;
    t = Clamp01(f / e);
  } else if (e <= kDegenerate) {
    t = 0.0;
    s = Clamp01(-c / a);
  } else {
    const double b = u.dot(w);
    const double det = a * e - b * b;  // >= 0 (Cauchy-Schwarz); 0 for parallel segments
    // Best s on the infinite lines (clamped); for parallel lines any s works: take s = 0.
    s = det > kDegenerate * a * e ? Clamp01((b * f - c * e) / det) : 0.0;
    // Best t for that s; if it leaves [0, 1], clamp t and re-minimise s for the clamped t.
    t = (b * s + f) / e;
    if (t < 0.0) {
      t = 0.0;
      s = Clamp01(-c / a);
    } else if (t > 1.0) {
      t = 1.0;
      s = Clamp01((b - c) / a);
    }
  }
  SegmentClosest out;
  out.s = s;
  out.t = t;
  out.point_p = p0 + s * u;
  out.point_q = q0 + t * w;
  out.distance = (out.point_p - out.point_q).norm();
  return out;
}

}  // namespace fw::ik
