// segment_distance.h: closest points between two line segments in 3-D (capsule distance core,
// thesis 3.6.2).
#pragma once

#include "firmware/core/types.h"

namespace fw::ik {

// Closest points of segments P(s) = p0 + s (p1 - p0) and Q(t) = q0 + t (q1 - q0), s, t in [0, 1].
struct SegmentClosest {
  double s = 0.0;              // parameter of the closest point on P
  double t = 0.0;              // parameter of the closest point on Q
  Vec3 point_p = Vec3::Zero(); // P(s), same frame as the inputs
  Vec3 point_q = Vec3::Zero(); // Q(t)
  double distance = 0.0;       // |P(s) - Q(t)|, same unit as the inputs
};

// Minimises |P(s) - Q(t)| over the unit square in closed form (the unconstrained minimum of the
// quadratic, clamped onto an edge and re-minimised along it). Degenerate segments (points) and
// parallel segments are handled: for parallel segments one of the minimising pairs is returned.
// Inputs must be finite (the caller checks); no allocation, no loops.
SegmentClosest ClosestPointsOfSegments(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1);

}  // namespace fw::ik
